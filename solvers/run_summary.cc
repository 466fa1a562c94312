#include "solvers/run_summary.h"

#include <type_traits>

namespace evtrack {

void RunSummary::ToJson(nlohmann::json* j) const {
  Fields(*this, [j](const char* key, const auto& field) { (*j)[key] = field; });
}

Status RunSummary::FromJson(const nlohmann::json& j, const std::string& where, RunSummary* out) {
  if (!j.is_object()) return Status::Error(where + ": expected a JSON object");
  RunSummary r;
  std::string error;
  Fields(r, [&](const char* key, auto& field) {
    if (!error.empty()) return;
    using T = std::decay_t<decltype(field)>;
    if (!j.contains(key)) {
      error = where + ": key '" + key + "' is missing";
      return;
    }
    const nlohmann::json& v = j[key];
    const bool ok = std::is_same_v<T, std::string> ? v.is_string()
                    : std::is_integral_v<T>        ? v.is_number_integer()
                                                   : v.is_number();
    if (!ok) {
      error = where + ": key '" + key + "' has the wrong type (" + v.type_name() + ")";
      return;
    }
    field = v.get<T>();
  });
  if (!error.empty()) return Status::Error(error);
  *out = std::move(r);
  return Status::Ok();
}

}  // namespace evtrack
