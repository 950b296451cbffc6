/* pavedyn benchmark — counters of the counted vehicle kernel (bench/floor; not part of the library).
 * floor_hit(file, line): one entry of the lane loop at that header line (floor_count_kernel.c);
 * the table lives in bench_floor.c (one process, one thread: the counting run is sequential). */
#ifndef PD_FLOOR_COUNT_H
#define PD_FLOOR_COUNT_H

struct pd_bv_launch;
void floor_hit(const char *file, int line);

int floor_count_width_0(void);
int floor_count_width_1(void);
int floor_count_width_2(void);
void floor_count_block_0(const struct pd_bv_launch *a);
void floor_count_block_1(const struct pd_bv_launch *a);
void floor_count_block_2(const struct pd_bv_launch *a);

#endif
