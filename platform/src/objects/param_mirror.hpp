// Shared by every object that reads parameters: apply CMD's ParamChanged to the object's own
// ParamSet copy (paper §2: objects share no memory, so each holds its copy and is told of every
// change). CMD validated the change already; a refusal here means the copies disagree, which is a
// defect: it is logged, never ignored.
#pragma once

#include <string>

#include "mer/platform/registry.hpp"
#include "mer/platform/scheduler.hpp"
#include "mer/platform/telemetry.hpp"

namespace mer::platform {

inline void apply_param_change(ParamSet& params, const ParamChanged& change, ObjectId self,
                               TelemetryLog& log, double t_s) {
  if (auto err = params.set(change.name.data(), change.value)) {
    log.add(t_s, NoteLog{std::string(name(self)) + ": parameter change not applied: " + err->message});
  }
}

}  // namespace mer::platform
