#include "metapg/report/run_environment.h"

#include <sys/utsname.h>
#include <unistd.h>

#include <fstream>
#include <thread>

#include "metapg/report/git_version.h"  // generated at build time (git_version.cmake)
#include "metapg/search/stored_data.h"

namespace metapg {
namespace {

constexpr std::string_view kMachinesKey = "machines";

std::string CpuModel() {
  std::ifstream cpuinfo("/proc/cpuinfo");
  std::string line;
  while (std::getline(cpuinfo, line)) {
    if (line.rfind("model name", 0) == 0) {
      const size_t colon = line.find(':');
      if (colon != std::string::npos) return line.substr(line.find_first_not_of(' ', colon + 1));
    }
  }
  return "unknown";
}

}  // namespace

std::string MetapgVersion() { return METAPG_GIT_VERSION; }

nlohmann::json ThisMachine() {
  char host[256] = {};
  if (gethostname(host, sizeof host - 1) != 0) host[0] = '\0';
  utsname name{};
  std::string os = "unknown";
  if (uname(&name) == 0) os = std::string(name.sysname) + " " + name.release;
  return {{"host", std::string(host)},
          {"cpu", CpuModel()},
          {"cores", std::thread::hardware_concurrency()},
          {"os", os}};
}

nlohmann::json RecordedMachines(ExperimentStore& store) {
  const std::optional<std::string> text = store.GetMeta(kMachinesKey);
  if (!text) return nlohmann::json::array();
  nlohmann::json list = ParseStoredJson(store, *text, "the list of machines");
  return list.is_array() ? list : nlohmann::json::array();
}

void RecordRunEnvironment(ExperimentStore& store) {
  store.SetMeta("metapg_version", MetapgVersion());
  nlohmann::json machines = RecordedMachines(store);
  const nlohmann::json here = ThisMachine();
  for (const nlohmann::json& m : machines) {
    if (m == here) return;
  }
  machines.push_back(here);
  store.SetMeta(kMachinesKey, machines.dump());
}

}  // namespace metapg
