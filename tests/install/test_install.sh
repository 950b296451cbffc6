#!/usr/bin/env bash
# pavedyn tests — install the build into a temporary prefix and build a
# downstream program with find_package(pavedyn) and with pkg-config.
set -u
t=$(mktemp -d); trap 'rm -rf "$t"' EXIT
pass=0; fail=0
ok() { echo "PASS: $1"; pass=$((pass+1)); }
bad() { echo "FAIL: $1"; fail=$((fail+1)); }
if cmake --install "$PD_BUILD" --prefix "$t/prefix" >"$t/install.log" 2>&1; then ok "cmake --install"; else bad "cmake --install"; cat "$t/install.log"; fi
for f in include/pavedyn/pavedyn.h include/pavedyn/version.h lib/cmake/pavedyn/pavedynConfig.cmake lib/pkgconfig/pavedyn.pc bin/pavedyn; do
  [ -e "$t/prefix/$f" ] && ok "installed $f" || bad "installed $f"
done
# The public API carries no internals (issue 13 item 4): the kernel memory layout, the DGEMM
# benchmark and the Philox test hook live in host/private/ headers, and one axle capacity is left.
for sym in pd_vehicle_pack pd_vehicle_state_size pd_vehicle_param_size pd_vehicle_tire_data pd_dgemm_measure \
           pd_dgemm_rate pd_backend_philox4x32 PD_VEHICLE_MAX_AXLES PD_DAMAGE_MAX_AXLES pd_internal; do
  if grep -rqw "$sym" "$t/prefix/include/pavedyn"; then bad "installed headers name the internal $sym"; fi
done
[ "$(grep -rh '#define PD_[A-Z_]*MAX_AXLES\b' "$t/prefix/include/pavedyn" | wc -l)" -eq 1 ] \
  && ok "one axle capacity (PD_MAX_AXLES) in the installed headers" || bad "axle capacity constants"
ls "$t/prefix/include/pavedyn" | grep -qv '\.h$' && bad "a non-header in include/pavedyn"
# Build the consumer with the compiler of this build (a sanitized static library
# needs the same compiler's sanitizer runtime).
cc=$(sed -n 's/^CMAKE_C_COMPILER:[A-Z]*=//p' "$PD_BUILD/CMakeCache.txt")
if cmake -S "$PD_ROOT/tests/install/consumer" -B "$t/cb" -DCMAKE_PREFIX_PATH="$t/prefix" ${cc:+-DCMAKE_C_COMPILER="$cc"} >"$t/cfg.log" 2>&1 &&
   cmake --build "$t/cb" >"$t/build.log" 2>&1 && "$t/cb/consumer"; then ok "find_package(pavedyn) consumer builds and runs"
else bad "find_package consumer"; tail -n 20 "$t/cfg.log" "$t/build.log"; fi
if PKG_CONFIG_PATH="$t/prefix/lib/pkgconfig" pkg-config --cflags --libs pavedyn >/dev/null 2>&1; then ok "pkg-config pavedyn"; else bad "pkg-config pavedyn"; fi
# The same consumer linked with nothing but pkg-config's static flags (libpavedyn.a and every
# private dependency from Libs.private / Requires.private): the .pc file must name all of them.
# --define-prefix: the .pc was configured for CMAKE_INSTALL_PREFIX; this install is elsewhere.
pc() { PKG_CONFIG_PATH="$t/prefix/lib/pkgconfig" pkg-config --define-prefix "$@" pavedyn; }
if command -v pkg-config >/dev/null && pc --exists; then
  if ${cc:-cc} -std=c11 $(pc --cflags) "$PD_ROOT/tests/install/consumer/main.c" -o "$t/consumer_pc" $(pc --static --libs) \
       >"$t/pc.log" 2>&1 && "$t/consumer_pc" >/dev/null; then ok "consumer linked with pkg-config --static --libs pavedyn builds and runs"
  else bad "static link with pkg-config --static --libs pavedyn: $(pc --static --libs)"; tail -n 20 "$t/pc.log"; fi
else bad "pkg-config --define-prefix pavedyn"; fi
echo "$pass passed, $fail failed"
[ $fail -eq 0 ]
