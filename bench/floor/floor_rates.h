/* pavedyn benchmark — the machine's achievable floating-point rates (bench/floor/floor_rates.c). */
#ifndef PD_FLOOR_RATES_H
#define PD_FLOOR_RATES_H
/* Runs every microbenchmark for `seconds` each on 1 and 2 threads and DGEMM beside them; prints. */
int floor_rates(double seconds);
#endif
