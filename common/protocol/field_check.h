#pragma once

#include <cstddef>
#include <type_traits>
#include <utility>

namespace dcada::protocol {

/// Compile-time inspection of plain message structs: counts the fields of an aggregate and
/// checks that every field is a scalar (arithmetic or enum: no array, pointer, string or
/// sequence), so that a message maps onto a fixed-size DDS type of scalar members.
namespace internal {

// converts to any type; only used in unevaluated contexts
struct AnyField {
  template <class T>
  constexpr operator T() const noexcept;  // NOLINT(google-explicit-constructor)
};

template <class T, class... A>
constexpr std::size_t FieldCount() {
  if constexpr (requires { T{A{}..., AnyField{}}; }) {
    return FieldCount<T, A..., AnyField>();
  } else {
    return sizeof...(A);
  }
}

// whether the field at position K takes a braced list of two values: an array (C-style or
// std::array) or a nested struct; C arrays also make FieldCount over-count (brace elision)
template <class T, std::size_t K>
constexpr bool AggregateAt() {
  return []<std::size_t... J>(std::index_sequence<J...>) {
    return requires { T{(void(J), AnyField{})..., {AnyField{}, AnyField{}}}; };
  }
  (std::make_index_sequence<K>{});
}

template <class T, std::size_t... K>
constexpr bool AnyAggregateField(std::index_sequence<K...>) {
  return (AggregateAt<T, K>() || ...);
}

template <class F>
inline constexpr bool kScalarField =
    std::is_arithmetic_v<std::remove_cvref_t<F>> || std::is_enum_v<std::remove_cvref_t<F>>;

template <class... F>
constexpr bool AllScalar() {
  return (kScalarField<F> && ...);
}

// the field types through a structured binding of the counted arity (up to 24 fields)
template <class T>
constexpr bool FieldsScalar() {
  constexpr std::size_t kArity = FieldCount<T>();
  T t{};
  if constexpr (kArity == 0 || kArity > 24 ||
                AnyAggregateField<T>(std::make_index_sequence<kArity>{})) {
    return false;  // empty, too many fields to inspect, or a field that is itself an aggregate
  } else if constexpr (kArity == 1) {
    auto& [f0] = t;
    return AllScalar<decltype(f0)>();
  } else if constexpr (kArity == 2) {
    auto& [f0, f1] = t;
    return AllScalar<decltype(f0), decltype(f1)>();
  } else if constexpr (kArity == 3) {
    auto& [f0, f1, f2] = t;
    return AllScalar<decltype(f0), decltype(f1), decltype(f2)>();
  } else if constexpr (kArity == 4) {
    auto& [f0, f1, f2, f3] = t;
    return AllScalar<decltype(f0), decltype(f1), decltype(f2), decltype(f3)>();
  } else if constexpr (kArity == 5) {
    auto& [f0, f1, f2, f3, f4] = t;
    return AllScalar<decltype(f0), decltype(f1), decltype(f2), decltype(f3), decltype(f4)>();
  } else if constexpr (kArity == 6) {
    auto& [f0, f1, f2, f3, f4, f5] = t;
    return AllScalar<decltype(f0), decltype(f1), decltype(f2), decltype(f3), decltype(f4),
                     decltype(f5)>();
  } else if constexpr (kArity == 7) {
    auto& [f0, f1, f2, f3, f4, f5, f6] = t;
    return AllScalar<decltype(f0), decltype(f1), decltype(f2), decltype(f3), decltype(f4),
                     decltype(f5), decltype(f6)>();
  } else if constexpr (kArity == 8) {
    auto& [f0, f1, f2, f3, f4, f5, f6, f7] = t;
    return AllScalar<decltype(f0), decltype(f1), decltype(f2), decltype(f3), decltype(f4),
                     decltype(f5), decltype(f6), decltype(f7)>();
  } else if constexpr (kArity == 9) {
    auto& [f0, f1, f2, f3, f4, f5, f6, f7, f8] = t;
    return AllScalar<decltype(f0), decltype(f1), decltype(f2), decltype(f3), decltype(f4),
                     decltype(f5), decltype(f6), decltype(f7), decltype(f8)>();
  } else if constexpr (kArity == 10) {
    auto& [f0, f1, f2, f3, f4, f5, f6, f7, f8, f9] = t;
    return AllScalar<decltype(f0), decltype(f1), decltype(f2), decltype(f3), decltype(f4),
                     decltype(f5), decltype(f6), decltype(f7), decltype(f8), decltype(f9)>();
  } else if constexpr (kArity == 11) {
    auto& [f0, f1, f2, f3, f4, f5, f6, f7, f8, f9, f10] = t;
    return AllScalar<decltype(f0), decltype(f1), decltype(f2), decltype(f3), decltype(f4),
                     decltype(f5), decltype(f6), decltype(f7), decltype(f8), decltype(f9),
                     decltype(f10)>();
  } else if constexpr (kArity == 12) {
    auto& [f0, f1, f2, f3, f4, f5, f6, f7, f8, f9, f10, f11] = t;
    return AllScalar<decltype(f0), decltype(f1), decltype(f2), decltype(f3), decltype(f4),
                     decltype(f5), decltype(f6), decltype(f7), decltype(f8), decltype(f9),
                     decltype(f10), decltype(f11)>();
  } else if constexpr (kArity == 13) {
    auto& [f0, f1, f2, f3, f4, f5, f6, f7, f8, f9, f10, f11, f12] = t;
    return AllScalar<decltype(f0), decltype(f1), decltype(f2), decltype(f3), decltype(f4),
                     decltype(f5), decltype(f6), decltype(f7), decltype(f8), decltype(f9),
                     decltype(f10), decltype(f11), decltype(f12)>();
  } else if constexpr (kArity == 14) {
    auto& [f0, f1, f2, f3, f4, f5, f6, f7, f8, f9, f10, f11, f12, f13] = t;
    return AllScalar<decltype(f0), decltype(f1), decltype(f2), decltype(f3), decltype(f4),
                     decltype(f5), decltype(f6), decltype(f7), decltype(f8), decltype(f9),
                     decltype(f10), decltype(f11), decltype(f12), decltype(f13)>();
  } else if constexpr (kArity == 15) {
    auto& [f0, f1, f2, f3, f4, f5, f6, f7, f8, f9, f10, f11, f12, f13, f14] = t;
    return AllScalar<decltype(f0), decltype(f1), decltype(f2), decltype(f3), decltype(f4),
                     decltype(f5), decltype(f6), decltype(f7), decltype(f8), decltype(f9),
                     decltype(f10), decltype(f11), decltype(f12), decltype(f13), decltype(f14)>();
  } else if constexpr (kArity == 16) {
    auto& [f0, f1, f2, f3, f4, f5, f6, f7, f8, f9, f10, f11, f12, f13, f14, f15] = t;
    return AllScalar<decltype(f0), decltype(f1), decltype(f2), decltype(f3), decltype(f4),
                     decltype(f5), decltype(f6), decltype(f7), decltype(f8), decltype(f9),
                     decltype(f10), decltype(f11), decltype(f12), decltype(f13), decltype(f14),
                     decltype(f15)>();
  } else if constexpr (kArity == 17) {
    auto& [f0, f1, f2, f3, f4, f5, f6, f7, f8, f9, f10, f11, f12, f13, f14, f15, f16] = t;
    return AllScalar<decltype(f0), decltype(f1), decltype(f2), decltype(f3), decltype(f4),
                     decltype(f5), decltype(f6), decltype(f7), decltype(f8), decltype(f9),
                     decltype(f10), decltype(f11), decltype(f12), decltype(f13), decltype(f14),
                     decltype(f15), decltype(f16)>();
  } else if constexpr (kArity == 18) {
    auto& [f0, f1, f2, f3, f4, f5, f6, f7, f8, f9, f10, f11, f12, f13, f14, f15, f16, f17] = t;
    return AllScalar<decltype(f0), decltype(f1), decltype(f2), decltype(f3), decltype(f4),
                     decltype(f5), decltype(f6), decltype(f7), decltype(f8), decltype(f9),
                     decltype(f10), decltype(f11), decltype(f12), decltype(f13), decltype(f14),
                     decltype(f15), decltype(f16), decltype(f17)>();
  } else if constexpr (kArity == 19) {
    auto& [f0, f1, f2, f3, f4, f5, f6, f7, f8, f9, f10, f11, f12, f13, f14, f15, f16, f17, f18] = t;
    return AllScalar<decltype(f0), decltype(f1), decltype(f2), decltype(f3), decltype(f4),
                     decltype(f5), decltype(f6), decltype(f7), decltype(f8), decltype(f9),
                     decltype(f10), decltype(f11), decltype(f12), decltype(f13), decltype(f14),
                     decltype(f15), decltype(f16), decltype(f17), decltype(f18)>();
  } else if constexpr (kArity == 20) {
    auto& [f0, f1, f2, f3, f4, f5, f6, f7, f8, f9, f10, f11, f12, f13, f14, f15, f16, f17, f18,
           f19] = t;
    return AllScalar<decltype(f0), decltype(f1), decltype(f2), decltype(f3), decltype(f4),
                     decltype(f5), decltype(f6), decltype(f7), decltype(f8), decltype(f9),
                     decltype(f10), decltype(f11), decltype(f12), decltype(f13), decltype(f14),
                     decltype(f15), decltype(f16), decltype(f17), decltype(f18), decltype(f19)>();
  } else if constexpr (kArity == 21) {
    auto& [f0, f1, f2, f3, f4, f5, f6, f7, f8, f9, f10, f11, f12, f13, f14, f15, f16, f17, f18, f19,
           f20] = t;
    return AllScalar<decltype(f0), decltype(f1), decltype(f2), decltype(f3), decltype(f4),
                     decltype(f5), decltype(f6), decltype(f7), decltype(f8), decltype(f9),
                     decltype(f10), decltype(f11), decltype(f12), decltype(f13), decltype(f14),
                     decltype(f15), decltype(f16), decltype(f17), decltype(f18), decltype(f19),
                     decltype(f20)>();
  } else if constexpr (kArity == 22) {
    auto& [f0, f1, f2, f3, f4, f5, f6, f7, f8, f9, f10, f11, f12, f13, f14, f15, f16, f17, f18, f19,
           f20, f21] = t;
    return AllScalar<decltype(f0), decltype(f1), decltype(f2), decltype(f3), decltype(f4),
                     decltype(f5), decltype(f6), decltype(f7), decltype(f8), decltype(f9),
                     decltype(f10), decltype(f11), decltype(f12), decltype(f13), decltype(f14),
                     decltype(f15), decltype(f16), decltype(f17), decltype(f18), decltype(f19),
                     decltype(f20), decltype(f21)>();
  } else if constexpr (kArity == 23) {
    auto& [f0, f1, f2, f3, f4, f5, f6, f7, f8, f9, f10, f11, f12, f13, f14, f15, f16, f17, f18, f19,
           f20, f21, f22] = t;
    return AllScalar<decltype(f0), decltype(f1), decltype(f2), decltype(f3), decltype(f4),
                     decltype(f5), decltype(f6), decltype(f7), decltype(f8), decltype(f9),
                     decltype(f10), decltype(f11), decltype(f12), decltype(f13), decltype(f14),
                     decltype(f15), decltype(f16), decltype(f17), decltype(f18), decltype(f19),
                     decltype(f20), decltype(f21), decltype(f22)>();
  } else {
    static_assert(kArity == 24);
    auto& [f0, f1, f2, f3, f4, f5, f6, f7, f8, f9, f10, f11, f12, f13, f14, f15, f16, f17, f18, f19,
           f20, f21, f22, f23] = t;
    return AllScalar<decltype(f0), decltype(f1), decltype(f2), decltype(f3), decltype(f4),
                     decltype(f5), decltype(f6), decltype(f7), decltype(f8), decltype(f9),
                     decltype(f10), decltype(f11), decltype(f12), decltype(f13), decltype(f14),
                     decltype(f15), decltype(f16), decltype(f17), decltype(f18), decltype(f19),
                     decltype(f20), decltype(f21), decltype(f22), decltype(f23)>();
  }
}

}  // namespace internal

/// True when T is a fixed-size message of scalar fields only: a trivially copyable,
/// standard-layout aggregate whose every field is arithmetic or an enum.
template <class T>
constexpr bool IsScalarMessage() {
  if constexpr (!std::is_aggregate_v<T> || !std::is_trivially_copyable_v<T> ||
                !std::is_standard_layout_v<T>) {
    return false;
  } else {
    return internal::FieldsScalar<T>();
  }
}

}  // namespace dcada::protocol
