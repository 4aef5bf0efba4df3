/* bench_timed.c: the timed step of owt-bench-step in a translation unit of its own, so the
 * compiler cannot inline it into the loop: tools/bench's step profile switches callgrind's
 * collection on inside bench_timed_step only (--toggle-collect), which leaves the warm-up
 * steps (the first call after a reset solves every BEM element) out of the per-step figures. */
#include "bench_sim.h"

int bench_timed_step(struct owt_sim *sim, const struct owt_sim_cmd *cmd, struct owt_sim_out *out)
{
    return owt_sim_step(sim, cmd, out);
}
