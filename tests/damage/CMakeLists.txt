# Damage module tests (label `damage` on all): fatigue curves against the published equations,
# Miner sums and curve files (unit), ASTM E1049-85 rainflow counting (unit), the damage plan:
# superposition vs static solves, static vs dynamic, equivalency factor, wander, accumulators
# (validation), station-spacing convergence with a simulated vehicle (validation), and the
# `pavedyn fatigue|rainflow|damage` command lines (cli). Sources and tolerances in each file.
pd_add_test(NAME damage_fatigue SOURCES test_damage_fatigue.c LABELS unit damage TIMEOUT 60)
pd_add_test(NAME damage_rainflow SOURCES test_damage_rainflow.c LABELS unit damage TIMEOUT 60)
pd_add_test(NAME damage_plan SOURCES test_damage_plan.c LABELS validation damage TIMEOUT 300)
pd_add_script_test(NAME damage_cli SCRIPT "${CMAKE_CURRENT_SOURCE_DIR}/test_damage_cli.sh" LABELS cli damage TIMEOUT 300)
pd_add_test(NAME damage_convergence SOURCES test_damage_convergence.c LABELS validation damage TIMEOUT 300)
# issue 10: a plan follows its updated model (refresh, set_condition) == fresh plans
pd_add_test(NAME damage_update SOURCES test_damage_update.c LABELS validation damage TIMEOUT 300)
# damage per pass in the FE mesh (6 / 4 / 3 in, Richardson; docs/validation.md "Mesh convergence of
# the damage per pass"): label slow (builds three plans, the 3 in one on 53k DOF)
pd_add_test(NAME damage_mesh SOURCES test_damage_mesh.c LABELS validation damage slow TIMEOUT 900)
