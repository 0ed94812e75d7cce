#include "hil/campaign/campaign_slurm.hpp"

#include <fmt/core.h>
#include <sys/stat.h>

#include <filesystem>
#include <random>

#include "hil/campaign/campaign.hpp"
#include "hil/campaign/campaign_files.hpp"
#include "hil/campaign/campaign_spec.hpp"
#include "hil/campaign/json_access.hpp"

namespace hitch::hil::campaign {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

std::string random_token() {
  std::random_device device;
  std::string token = host_name() + "-";
  for (int i = 0; i < 4; ++i) token += fmt::format("{:08x}", device());
  return token;
}

std::string directives(const SlurmOptions& o) {
  std::string out;
  if (!o.partition.empty()) out += "#SBATCH --partition=" + o.partition + "\n";
  if (!o.time.empty()) out += "#SBATCH --time=" + o.time + "\n";
  return out;
}

std::string shards_script(const SlurmOptions& o, const std::string& name, const fs::path& dir, const std::string& token) {
  const std::string q_dir = shell_quote(dir.string());
  const std::string hitch = shell_quote(o.executable);
  return fmt::format(
      "#!/bin/bash\n"
      "# Campaign {name}: shard task K of {n} runs the campaign's runs k with k mod {n} = K into {dir}/shards/K.\n"
      "# Written by `hitch campaign slurm`; submit with {dir}/slurm/submit.sh (or sbatch --array=LIST this file).\n"
      "#SBATCH --job-name=hitch-{name}\n"
      "#SBATCH --array=0-{last}\n"
      "#SBATCH --cpus-per-task={cpus}\n"
      "#SBATCH --output={dir}/slurm/logs/shard-%a.out\n"
      "{directives}"
      "set -u\n"
      "k=${{SLURM_ARRAY_TASK_ID:?submit this script with sbatch --array}}\n"
      "dir={q_dir}\n"
      "# The campaign folder must be on a filesystem every node sees: the submitting host wrote this marker.\n"
      "if [ \"$(cat \"$dir/slurm/marker\" 2>/dev/null)\" != {token} ]; then\n"
      "  echo \"hitch campaign: $dir/slurm/marker is missing or not the one the submitting host wrote, on $(hostname):\" \\\n"
      "       \"$dir must be on a filesystem every node sees (NFS, Lustre, GPFS, ...)\" >&2\n"
      "  exit 2\n"
      "fi\n"
      "if [ -f \"$dir/shards/$k/shard.json\" ]; then\n"
      "  exec {hitch} campaign run --resume \"$dir/shards/$k\" --jobs {cpus} --run-time-limit-s {limit}\n"
      "fi\n"
      "exec {hitch} campaign run --spec {spec} --out \"$dir/shards/$k\" --shard \"$k/{n}\" --jobs {cpus} "
      "--run-time-limit-s {limit}\n",
      fmt::arg("name", name), fmt::arg("n", o.array), fmt::arg("last", o.array - 1), fmt::arg("cpus", o.cpus_per_task),
      fmt::arg("dir", dir.string()), fmt::arg("q_dir", q_dir), fmt::arg("directives", directives(o)),
      fmt::arg("token", shell_quote(token)), fmt::arg("hitch", hitch), fmt::arg("spec", shell_quote(o.spec)),
      fmt::arg("limit", o.run_time_limit_s));
}

std::string merge_script(const SlurmOptions& o, const std::string& name, const fs::path& dir) {
  return fmt::format(
      "#!/bin/bash\n"
      "# Campaign {name}: merges the {n} shards into {dir}/campaign.json and campaign.md; when a shard task\n"
      "# failed, lists the failed tasks and the sbatch line that reruns only them, and exits 2.\n"
      "#SBATCH --job-name=hitch-{name}-merge\n"
      "#SBATCH --output={dir}/slurm/logs/merge-%j.out\n"
      "{directives}"
      "set -u\n"
      "dir={q_dir}\n"
      "shards=()\n"
      "for ((k = 0; k < {n}; k++)); do shards+=(\"$dir/shards/$k\"); done\n"
      "exec {hitch} campaign merge --out \"$dir\" \"${{shards[@]}}\"\n",
      fmt::arg("name", name), fmt::arg("n", o.array), fmt::arg("dir", dir.string()),
      fmt::arg("q_dir", shell_quote(dir.string())), fmt::arg("directives", directives(o)),
      fmt::arg("hitch", shell_quote(o.executable)));
}

std::string submit_script(const SlurmOptions& o, const fs::path& dir) {
  return fmt::format(
      "#!/bin/bash\n"
      "# Submits the shard array (every task, or the sbatch --array list given, e.g. 1,3) and the merge after\n"
      "# it: with afterok it merges; with afternotok (a task failed) it lists the failed tasks. Slurm cancels\n"
      "# the one whose dependency can no longer be met. Prints the job ids and writes them to slurm/jobs.\n"
      "set -euo pipefail\n"
      "dir={q_dir}\n"
      "tasks=${{1:-0-{last}}}\n"
      "array=$(sbatch --parsable --array=\"$tasks\" \"$dir/slurm/shards.sbatch\")\n"
      "array=${{array%%;*}}\n"
      "merge=$(sbatch --parsable --kill-on-invalid-dep=yes --dependency=afterok:$array \"$dir/slurm/merge.sbatch\")\n"
      "report=$(sbatch --parsable --kill-on-invalid-dep=yes --dependency=afternotok:$array \"$dir/slurm/merge.sbatch\")\n"
      "printf '%s\\n' \"${{merge%%;*}}\" \"${{report%%;*}}\" \"$array\" > \"$dir/slurm/jobs\"\n"
      "echo \"submitted: shard array $array (tasks $tasks), merge ${{merge%%;*}} (afterok), \"\\\n"
      "     \"failed-task report ${{report%%;*}} (afternotok); hitch campaign status $dir\"\n",
      fmt::arg("q_dir", shell_quote(dir.string())), fmt::arg("last", o.array - 1));
}

bool write_script(const fs::path& file, const std::string& text, bool executable) {
  if (!write_file_atomically(file.string(), text)) return false;
  return !executable || ::chmod(file.c_str(), 0755) == 0;
}

}  // namespace

std::string shell_quote(const std::string& text) {
  std::string out = "'";
  for (const char c : text) {
    if (c == '\'') {
      out.append("'\\''");
    } else {
      out.push_back(c);
    }
  }
  out.push_back('\'');
  return out;
}

SlurmScripts write_slurm_scripts(const SlurmOptions& given) {
  SlurmScripts scripts;
  SlurmOptions o = given;
  if (o.array < 1) {
    scripts.exit_code = 2;
    scripts.errors.push_back(fmt::format("--array {}: at least 1 task", o.array));
    return scripts;
  }
  // Refused here, as `hitch campaign run` would refuse it in every task.
  if (const CampaignOutcome check = check_campaign(o.spec); check.exit_code != 0) {
    scripts.exit_code = check.exit_code;
    scripts.errors = check.errors;
    return scripts;
  }
  const SpecLoad load = load_campaign_file(o.spec);
  if (o.array > load.spec->run_count()) {
    scripts.exit_code = 2;
    scripts.errors.push_back(fmt::format("--array {}: more tasks than the campaign's {} runs", o.array,
                                         load.spec->run_count()));
    return scripts;
  }
  // The tasks start elsewhere: every path they use is absolute.
  o.spec = fs::absolute(o.spec).lexically_normal().string();
  o.executable = fs::absolute(o.executable).lexically_normal().string();
  const fs::path dir = fs::absolute(o.out_dir).lexically_normal();
  const fs::path slurm = dir / "slurm";
  std::error_code ec;
  fs::create_directories(slurm / "logs", ec);
  fs::create_directories(dir / "shards", ec);
  const std::string token = random_token();
  scripts.shards_script = (slurm / "shards.sbatch").string();
  scripts.merge_script = (slurm / "merge.sbatch").string();
  scripts.submit_script = (slurm / "submit.sh").string();
  const json description = {{"schema", kSlurmSchema},
                            {"array", o.array},
                            {"spec", o.spec},
                            {"out", dir.string()},
                            {"hitch", o.executable},
                            {"shards_script", scripts.shards_script},
                            {"merge_script", scripts.merge_script},
                            {"submit_script", scripts.submit_script},
                            {"marker", (slurm / "marker").string()}};
  if (ec || !write_file_atomically((slurm / "marker").string(), token + "\n") ||
      !write_script(scripts.shards_script, shards_script(o, load.spec->name, dir, token), false) ||
      !write_script(scripts.merge_script, merge_script(o, load.spec->name, dir), false) ||
      !write_script(scripts.submit_script, submit_script(o, dir), true) ||
      !write_file_atomically((dir / kSlurmFile).string(), description.dump(1) + "\n")) {
    scripts.exit_code = 1;
    scripts.errors.push_back("cannot write the scripts in " + slurm.string());
  }
  return scripts;
}

std::string slurm_rerun_advice(const std::string& out_dir, const std::vector<int>& failed_shards) {
  const JsonFile file = read_json_file((fs::path(out_dir) / kSlurmFile).string());
  if (!file.json || failed_shards.empty()) return "";
  std::string tasks;
  for (const int k : failed_shards) {
    if (!tasks.empty()) tasks.push_back(',');
    tasks.append(std::to_string(k));
  }
  const std::string shards = string_at(*file.json, {"shards_script"}, "slurm/shards.sbatch");
  const std::string submit = string_at(*file.json, {"submit_script"}, "slurm/submit.sh");
  return fmt::format("failed shard tasks: {}\n"
                     "rerun only them: sbatch --array={} {}\n"
                     "then merge again, or do both in one: bash {} {}\n",
                     tasks, tasks, shell_quote(shards), shell_quote(submit), tasks);
}

}  // namespace hitch::hil::campaign
