// B1 on refined meshes: "B1_80x4x4" (the per-step cost at the old default step) and
// "B1_160x8x8" (the section refined) with "B1_320x8x8" beside it for its peak memory.
#include <omp.h>

#include "b1_run.hpp"
#include "peak_rss.hpp"
#include "sections.hpp"

namespace bench {

void b1_80x4x4_section(Json& json, int threads) {
  omp_set_num_threads(threads);
  const RunResult big = run_b1({80, 4, 4}, 0.1, 1e-3);
  json.begin_object("B1_80x4x4");
  json.field("what", "B1 on the 80 x 4 x 4 mesh to t = 0.1 s with dt = 1e-3 s (as before the factor reuse, to "
                     "compare per-step costs)");
  write_run(json, big);
  json.field("notes", split_note);
  json.end_object();
}

void section_refinement_section(Json& json, int threads) {
  omp_set_num_threads(threads);
  // 160 x 8 x 8: the ramp to the full step is stepped untimed, then 25 steps of 2 ms
  // timed (five output intervals: a step's cost varies with the stick/slip pattern).
  reset_peak_rss();
  const RunResult r = run_b1({160, 8, 8}, 0.056, b1_dt, 0.006);
  const double rss = peak_rss_mib();
  json.begin_object("B1_160x8x8");
  json.field("what", "B1 on the 160 x 8 x 8 mesh (section refined), B1's step policy: steps from t = timed_from "
                     "to t_end timed after the untimed ramp");
  write_run(json, r);
  json.field("peak_rss_mib", rss);
  json.field("notes", split_note);
  json.end_object();
  // The memory of the next mesh up: five fixed steps of B1 on 320 x 8 x 8.
  reset_peak_rss();
  const RunResult big = run_b1({320, 8, 8}, 0.01, b1_dt);
  json.begin_object("B1_320x8x8");
  json.field("what", "B1 on the 320 x 8 x 8 mesh, five steps of 2 ms: its peak memory");
  write_run(json, big);
  json.field("peak_rss_mib", peak_rss_mib());
  json.end_object();
}

}  // namespace bench
