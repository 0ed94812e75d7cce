#include "hil/report/path_csv.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace hitch::hil {

bool write_path_csv(const std::string& out_dir, const reference::Path& path, std::string& error) {
  constexpr double kStep_m = 0.1;  // fine enough that the plot's closest-vertex distance is within 5 mm
  const std::string file_name = out_dir + "/path.csv";
  std::FILE* file = std::fopen(file_name.c_str(), "w");
  if (file == nullptr) {
    error = "cannot write " + file_name;
    return false;
  }
  bool ok = std::fputs("s_m,x_m,y_m\n", file) >= 0;
  const auto steps = static_cast<long>(std::ceil(path.length_m() / kStep_m));
  for (long k = 0; k <= steps && ok; ++k) {
    const auto point = path.at(std::min(path.length_m(), static_cast<double>(k) * kStep_m));
    ok = std::fprintf(file, "%.17g,%.17g,%.17g\n", point.s_m, point.x_m, point.y_m) > 0;
  }
  if (std::fclose(file) != 0) ok = false;
  if (!ok) error = "writing " + file_name + " failed";
  return ok;
}

}  // namespace hitch::hil
