#include "bench/bench.h"

#include <algorithm>
#include <chrono>
#include <fstream>
#include <iomanip>
#include <sstream>
#include <thread>

#include "bench/predictor_bench.h"
#include "bench/startup_bench.h"
#include "core/error.h"
#include "core/file_util.h"

namespace gesture::bench {
namespace {

std::vector<Section>& Registry() {
  static std::vector<Section> sections;
  return sections;
}

std::string CpuModel() {
  std::ifstream in("/proc/cpuinfo");
  std::string line;
  while (std::getline(in, line)) {
    if (line.rfind("model name", 0) == 0) {
      const auto colon = line.find(':');
      if (colon != std::string::npos) return line.substr(std::min(line.size(), colon + 2));
    }
  }
  return "unknown";
}

}  // namespace

void RegisterSection(Section section) {
  auto& r = Registry();
  for (auto& s : r) {
    if (s.name == section.name) {
      s = std::move(section);
      return;
    }
  }
  r.push_back(std::move(section));
}

const std::vector<Section>& Sections() { return Registry(); }

void RegisterBuiltinSections() {
  RegisterSection(PredictorSection());
  RegisterSection(StartupSection());
}

double Median(std::vector<double> samples) {
  if (samples.empty()) return 0.0;
  std::sort(samples.begin(), samples.end());
  const size_t n = samples.size();
  return n % 2 == 1 ? samples[n / 2] : 0.5 * (samples[n / 2 - 1] + samples[n / 2]);
}

std::vector<double> TimeCalls(const std::function<void()>& f, int warmup, int repeats) {
  for (int i = 0; i < warmup; ++i) f();
  std::vector<double> out;
  out.reserve(static_cast<size_t>(std::max(0, repeats)));
  for (int i = 0; i < repeats; ++i) {
    const auto start = std::chrono::steady_clock::now();
    f();
    out.push_back(std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count());
  }
  return out;
}

std::string Fixed(double value, int digits) {
  std::ostringstream s;
  s << std::fixed << std::setprecision(digits) << value;
  return s.str();
}

std::vector<double> LoadAverage() {
  std::ifstream in("/proc/loadavg");
  std::vector<double> out(3);
  if (!(in >> out[0] >> out[1] >> out[2])) return {};
  return out;
}

nlohmann::json RunBench(const BenchParams& params, const std::vector<std::string>& only, std::ostream& out) {
  for (const auto& name : only) {
    const auto& r = Registry();
    if (std::none_of(r.begin(), r.end(), [&](const Section& s) { return s.name == name; })) {
      std::string names;
      for (const auto& s : r) names += (names.empty() ? "" : ", ") + s.name;
      throw Error("bench.section", "unknown bench section '" + name + "' (sections: " + names + ")", {.field = "only"});
    }
  }
  nlohmann::json j;
  j["format"] = "gesture-bench";
  j["version"] = 1;
  const auto load_start = LoadAverage();
  j["machine"] = {{"cpu", CpuModel()},
                  {"hardware_threads", std::thread::hardware_concurrency()},
                  {"load_average_start", load_start}};
  out << "gesture bench: " << CpuModel() << ", " << std::thread::hardware_concurrency() << " hardware threads";
  if (!load_start.empty()) out << ", load average " << Fixed(load_start[0], 2) << " at start";
  out << "\n";
  j["sections"] = nlohmann::json::object();
  for (const auto& s : Registry()) {
    if (!only.empty() && std::find(only.begin(), only.end(), s.name) == only.end()) continue;
    out << "\n== " << s.name << " ==\n";
    j["sections"][s.name] = s.run(params, out);
    out.flush();
  }
  const auto load_end = LoadAverage();
  j["machine"]["load_average_end"] = load_end;
  if (!load_end.empty()) out << "\nload average " << Fixed(load_end[0], 2) << " at end\n";
  return j;
}

void WriteBenchJson(const nlohmann::json& bench, const std::string& path) {
  WriteFileAtomic(path, bench.dump(2) + "\n");
}

}  // namespace gesture::bench
