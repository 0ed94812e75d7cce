#pragma once
// `hitch campaign slurm`: a campaign as a Slurm job array. In DIR/slurm/ it writes
//   shards.sbatch  the array: task K runs `hitch campaign run --shard K/N --out DIR/shards/K`
//                  (or `--resume DIR/shards/K` when that shard has started before), after
//                  checking the marker below;
//   merge.sbatch   `hitch campaign merge --out DIR DIR/shards/0 ... DIR/shards/N-1`;
//   submit.sh      submits the array (all tasks, or the list given) and merge.sbatch twice: with
//                  afterok (the merge) and afternotok (then the merge fails, listing the failed
//                  tasks and the sbatch line that reruns only them); the one whose dependency
//                  cannot be met any more is cancelled by Slurm (--kill-on-invalid-dep);
//   marker         a token only this command knows: a task that reads another (or none) is on
//                  a node that does not see DIR, and fails saying so;
//   slurm.json     the above, for `hitch campaign merge` and `status`;
//   logs/          each task's and merge's output.
// DIR, the spec, its base scenario and the hitch binary must be on a filesystem every node sees.
#include <nlohmann/json.hpp>

#include <string>
#include <vector>

namespace hitch::hil::campaign {

inline constexpr const char* kSlurmFile = "slurm/slurm.json";
inline constexpr const char* kSlurmSchema = "hitch.hil.campaign-slurm/1";

struct SlurmOptions {
  std::string spec;
  std::string out_dir;
  std::string executable;  // the hitch binary the tasks run, absolute
  int array = 1;           // N tasks
  int cpus_per_task = 1;   // each task's --jobs
  std::string partition;   // empty: the cluster's default
  std::string time;        // each task's --time, empty: the partition's default
  double run_time_limit_s = 600.0;
};

struct SlurmScripts {
  int exit_code = 0;  // 2 invalid spec or options, 1 could not write
  std::vector<std::string> errors;
  std::string submit_script;
  std::string shards_script;
  std::string merge_script;
};

SlurmScripts write_slurm_scripts(const SlurmOptions& options);

// For a merge into DIR that found these shards failed: the lines that rerun only them, or ""
// when DIR was not set up by write_slurm_scripts.
std::string slurm_rerun_advice(const std::string& out_dir, const std::vector<int>& failed_shards);

// 'text' for a POSIX shell.
std::string shell_quote(const std::string& text);

}  // namespace hitch::hil::campaign
