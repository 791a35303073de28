#pragma once
// Expected<T> and Error: how core reports failures that a user can cause (a bad file, an unsolvable
// sketch, a Boolean that fails). Nothing in core exits or aborts; a function that can fail returns
// Expected<T>, whose Error carries a message naming the file, value or stage that failed.
//
//   Expected<Grid3f> g = read_npy(path);
//   if (!g) return g.error();          // propagate
//   use(*g);

#include <cassert>
#include <optional>
#include <string>
#include <utility>
#include <variant>

namespace prismcad {

/// Broad class of a failure; lets callers (the CLI's exit code, the UI) react without parsing text.
enum class ErrorKind : int {
  Generic = 0,
  Io = 1,          ///< cannot open, read or write a file
  Format = 2,      ///< the content is not what the format requires
  Unsupported = 3, ///< valid but not something we handle (a dtype, a 4D array)
  InvalidValue = 4,///< a value out of range, NaN, an empty model
  Solver = 5,      ///< a constraint solve or optimisation failed
  Geometry = 6,    ///< a CAD operation failed or produced an invalid solid
  Cancelled = 7,   ///< the user cancelled long work
};

struct Error {
  ErrorKind kind = ErrorKind::Generic;
  std::string message;

  Error() = default;
  Error(ErrorKind k, std::string msg) : kind(k), message(std::move(msg)) {}
  explicit Error(std::string msg) : message(std::move(msg)) {}

  /// Returns a copy with `context` prepended: "context: message".
  Error context(const std::string& ctx) const { return Error(kind, ctx + ": " + message); }
};

/// Either a value of T or an Error. Minimal, with the parts of std::expected that we use.
template <typename T>
class [[nodiscard]] Expected {
 public:
  Expected(T value) : v_(std::in_place_index<0>, std::move(value)) {}  // NOLINT: implicit by design
  Expected(Error err) : v_(std::in_place_index<1>, std::move(err)) {}  // NOLINT

  bool has_value() const { return v_.index() == 0; }
  explicit operator bool() const { return has_value(); }

  T& value() & { assert(has_value()); return std::get<0>(v_); }
  const T& value() const& { assert(has_value()); return std::get<0>(v_); }
  T&& value() && { assert(has_value()); return std::get<0>(std::move(v_)); }
  T& operator*() & { return value(); }
  const T& operator*() const& { return value(); }
  T&& operator*() && { return std::move(*this).value(); }
  T* operator->() { return &value(); }
  const T* operator->() const { return &value(); }

  const Error& error() const { assert(!has_value()); return std::get<1>(v_); }

 private:
  std::variant<T, Error> v_;
};

/// Expected<void>: success or an Error.
template <>
class [[nodiscard]] Expected<void> {
 public:
  Expected() = default;
  Expected(Error err) : err_(std::move(err)) {}  // NOLINT
  bool has_value() const { return !err_.has_value(); }
  explicit operator bool() const { return has_value(); }
  const Error& error() const { assert(err_); return *err_; }

 private:
  std::optional<Error> err_;
};

using Status = Expected<void>;

inline Error make_error(ErrorKind kind, std::string msg) { return Error(kind, std::move(msg)); }

}  // namespace prismcad
