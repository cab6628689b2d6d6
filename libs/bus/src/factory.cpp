// The factory: the one place that knows which backends are compiled in.
#include <cstdlib>
#include <stdexcept>

#include "internal.hpp"
#include "wmr/bus/participant.hpp"

namespace wmr::bus {

namespace internal {
// Defined by the backends (backends/<name>/*_participant.cpp).
#ifdef WMR_BUS_HAVE_FASTDDS
std::shared_ptr<Participant> make_fastdds_participant(const ResolvedOptions& options);
#endif
#ifdef WMR_BUS_HAVE_CYCLONEDDS
std::shared_ptr<Participant> make_cyclonedds_participant(const ResolvedOptions& options);
#endif
}  // namespace internal

std::vector<std::string> available_backends() {
  std::vector<std::string> out;
#ifdef WMR_BUS_HAVE_FASTDDS
  out.emplace_back("fastdds");
#endif
#ifdef WMR_BUS_HAVE_CYCLONEDDS
  out.emplace_back("cyclonedds");
#endif
  return out;
}

std::string resolve_backend(std::string_view requested) {
  std::string name(requested);
  std::string origin = "requested";
  if (name.empty()) {
    if (const char* env = std::getenv("WMR_BACKEND"); env != nullptr && *env != '\0') {
      name = env;
      origin = "from WMR_BACKEND";
    } else {
      name = "fastdds";
      origin = "default";
    }
  }
  const auto available = available_backends();
  for (const auto& a : available) {
    if (a == name) return name;
  }
  throw std::invalid_argument("unknown DDS backend '" + name + "' (" + origin +
                              "): available: " + internal::join(available));
}

std::shared_ptr<Participant> make_participant(const ParticipantOptions& options) {
  const std::string backend = resolve_backend(options.backend);
  const internal::ResolvedOptions resolved = internal::resolve_options(options, backend);
  std::shared_ptr<Participant> p;
#ifdef WMR_BUS_HAVE_FASTDDS
  if (backend == "fastdds") p = internal::make_fastdds_participant(resolved);
#endif
#ifdef WMR_BUS_HAVE_CYCLONEDDS
  if (backend == "cyclonedds") p = internal::make_cyclonedds_participant(resolved);
#endif
  if (!p) throw std::logic_error("backend '" + backend + "' listed but not built");
  return options.intra_process ? internal::make_intra_process_participant(std::move(p)) : p;
}

}  // namespace wmr::bus
