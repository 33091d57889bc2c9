// mer/kernel/actions.hpp — what the kernel tells the rest of the flight software.
//
// `AdmitMotion` carries a MotionGrant: the only token DRIVE accepts to move a motor. Its
// constructor is private to the kernel, so no code outside kernel/ can make the rover move.
// Every step returns at most kMaxActions actions in a fixed-capacity list (no heap).
#pragma once

#include <array>
#include <cstdint>
#include <optional>
#include <variant>

#include "mer/kernel/faults.hpp"
#include "mer/kernel/state.hpp"
#include "mer/kernel/types.hpp"

namespace mer::kernel {

namespace detail {
struct Transitions;
}

class MotionGrant {
 public:
  [[nodiscard]] CommandId command() const noexcept { return command_; }
  [[nodiscard]] std::uint32_t serial() const noexcept { return serial_; }
  [[nodiscard]] const Primitive& primitive() const noexcept { return primitive_; }
  [[nodiscard]] std::uint32_t step_timeout_ms() const noexcept { return step_timeout_ms_; }

 private:
  friend struct detail::Transitions;
  MotionGrant(CommandId command, std::uint32_t serial, const Primitive& primitive,
              std::uint32_t step_timeout_ms) noexcept
      : command_(command), serial_(serial), primitive_(primitive), step_timeout_ms_(step_timeout_ms) {}
  CommandId command_;
  std::uint32_t serial_;
  Primitive primitive_;
  std::uint32_t step_timeout_ms_;
};

struct StopAllMotors {};
struct AdmitMotion {
  MotionGrant grant;
};
// A proposal refused (the command, if any, goes on) — or, with `command`, a command refused.
struct Veto {
  VetoReason reason = VetoReason::envelope;
  std::optional<CommandId> command;
};
struct Completion {
  CommandId command = 0;
  Outcome outcome = Outcome::success;
  std::optional<FaultType> fault;
  std::optional<VetoReason> veto;
};
struct FaultRaised {
  FaultType type = FaultType::TILT;
  FaultClass cls = FaultClass::motion;
};
struct ModeChanged {
  ModeId from = ModeId::idle;
  ModeId to = ModeId::idle;
};

using Action = std::variant<StopAllMotors, AdmitMotion, Veto, Completion, FaultRaised, ModeChanged>;

inline constexpr std::size_t kMaxActions = 8;

class ActionList {
 public:
  // Never fails in practice: no transition emits more than 6 actions (checked exhaustively);
  // an overflow is recorded rather than written out of bounds.
  void push(const Action& a) noexcept {
    if (size_ < items_.size()) {
      items_[size_] = a;
      ++size_;
    } else {
      overflowed_ = true;
    }
  }
  [[nodiscard]] std::size_t size() const noexcept { return size_; }
  [[nodiscard]] bool overflowed() const noexcept { return overflowed_; }
  [[nodiscard]] const Action& operator[](std::size_t i) const noexcept { return items_[i]; }
  [[nodiscard]] const Action* begin() const noexcept { return items_.data(); }
  // One past the last action (size_ <= the capacity): the range's end.
  [[nodiscard]] const Action* end() const noexcept {
    return items_.data() + size_;  // NOLINT(cppcoreguidelines-pro-bounds-pointer-arithmetic)
  }

  template <class T>
  [[nodiscard]] std::size_t count() const noexcept {
    std::size_t n = 0;
    for (const Action& a : *this) n += std::holds_alternative<T>(a) ? 1U : 0U;
    return n;
  }
  template <class T>
  [[nodiscard]] const T* find() const noexcept {
    for (const Action& a : *this) {
      if (const T* t = std::get_if<T>(&a)) return t;
    }
    return nullptr;
  }

 private:
  std::array<Action, kMaxActions> items_{};
  std::size_t size_ = 0;
  bool overflowed_ = false;
};

}  // namespace mer::kernel
