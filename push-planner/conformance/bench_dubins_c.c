/* Times dubins_shortest_path of Walker's C library (compiled with it by
 * bench_dubins_c.sh) on the same poses as push-planner's `dubins_shortest_path` bench. */
#include <stdio.h>
#include <time.h>
#include "dubins.h"

int main(void) {
    double q0[3] = {0.1, -0.3, 0.4};
    double q1[3] = {1.3, 0.8, -2.0};
    DubinsPath path;
    const int n = 5000000;
    double best = 1e30, total = 0.0;
    for (int rep = 0; rep < 7; rep++) {
        struct timespec a, b;
        clock_gettime(CLOCK_MONOTONIC, &a);
        for (int i = 0; i < n; i++) {
            q0[0] = 0.1 + (i & 7) * 1e-9; /* defeat hoisting */
            dubins_shortest_path(&path, q0, q1, 0.47);
            total += path.param[1];
        }
        clock_gettime(CLOCK_MONOTONIC, &b);
        double ns = ((b.tv_sec - a.tv_sec) * 1e9 + (b.tv_nsec - a.tv_nsec)) / n;
        if (ns < best) best = ns;
        printf("rep %d: %.1f ns per shortest path\n", rep, ns);
    }
    printf("best %.1f ns (checksum %g)\n", best, total);
    return 0;
}
