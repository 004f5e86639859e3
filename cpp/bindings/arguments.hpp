// What every binding source shares: checking and converting Python arguments, and the functions that add each
// concept's classes to the module. The Python-facing documentation lives in ei_framework/_kernel.pyi.
#pragma once

#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>

#include "geometry.hpp"

#include <cmath>
#include <cstdint>
#include <cstring>
#include <string>
#include <type_traits>
#include <utility>
#include <vector>

namespace ei_bind {

namespace py = pybind11;

void bind_geometry(py::module_& m);
void bind_learning(py::module_& m);
void bind_interval_books(py::module_& m);
void bind_fleet(py::module_& m);
void bind_waypoints(py::module_& m);

[[noreturn]] inline void bad(const std::string& message) { throw py::value_error(message); }

inline std::string describe(const py::array& a) {
  std::string shape = "(";
  for (py::ssize_t k = 0; k < a.ndim(); ++k) shape += (k ? ", " : "") + std::to_string(a.shape(k));
  if (a.ndim() == 1) shape += ",";
  return std::string(py::str(a.dtype())) + " array of shape " + shape + ")";
}

/// "Type(key=value, ...)" with each value as Python writes it (a float as repr prints it, a tuple, True), so
/// that every bound type prints alike and its repr reads back in Python. A field with an empty key is
/// positional and written as its str (an enum-like name).
inline std::string fields_repr(const char* type, const std::vector<std::pair<const char*, py::object>>& fields) {
  std::string out = std::string(type) + "(";
  for (std::size_t k = 0; k < fields.size(); ++k) {
    if (k > 0) out += ", ";
    const auto& [key, value] = fields[k];
    out += *key == '\0' ? std::string(py::str(value)) : std::string(key) + "=" + std::string(py::repr(value));
  }
  return out + ")";
}

template <class T>
struct is_std_vector : std::false_type {};
template <class T, class A>
struct is_std_vector<std::vector<T, A>> : std::true_type {};

/// A read-only property that is a numpy view of an array the bound object owns, kept alive by that object:
/// Python reads the fleet's state and the graph's counts at every event, so they are never copied. A
/// std::vector becomes a 1-D view; an Eigen matrix goes through pybind11's Eigen caster (include
/// <pybind11/eigen.h> where one is bound), which makes a view of a const reference read-only.
template <class Class, class Array>
void owned_view(py::class_<Class>& cls, const char* name, const Array& (Class::*getter)() const) {
  cls.def_property_readonly(name, [getter](py::object self) -> py::object {
    const Array& values = (self.cast<const Class&>().*getter)();
    if constexpr (is_std_vector<Array>::value) {
      using T = typename Array::value_type;
      py::array_t<T> view({static_cast<py::ssize_t>(values.size())}, {static_cast<py::ssize_t>(sizeof(T))},
                          values.data(), self);
      view.attr("flags").attr("writeable") = false;
      return std::move(view);
    } else {
      return py::cast(values, py::return_value_policy::reference_internal, self);
    }
  });
}

/// A member to bind under its own C++ name; EI_FIELD writes both from the one name, so that a Python attribute
/// cannot drift from the member it reads. The functions below bind a list of them, packed several to a line.
template <class Pointer>
struct Field {
  const char* name;
  Pointer pointer;
};
#define EI_FIELD(Type, member) ::ei_bind::Field<decltype(&Type::member)>{#member, &Type::member}

template <class Class, class... Pointers>
void readwrite_fields(py::class_<Class>& cls, const Field<Pointers>&... fields) {
  (cls.def_readwrite(fields.name, fields.pointer), ...);
}

template <class Class, class... Pointers>
void readonly_fields(py::class_<Class>& cls, const Field<Pointers>&... fields) {
  (cls.def_readonly(fields.name, fields.pointer), ...);
}

/// Read-only properties from const getters.
template <class Class, class... Getters>
void getter_properties(py::class_<Class>& cls, const Field<Getters>&... getters) {
  (cls.def_property_readonly(getters.name, getters.pointer), ...);
}

template <class Class, class... Getters>
void owned_views(py::class_<Class>& cls, const Field<Getters>&... getters) {
  (owned_view(cls, getters.name, getters.pointer), ...);
}

using FloatArray = py::array_t<double, py::array::c_style>;

/// Checks a float64 array argument (columns 0: shape (N,), else (N, columns)) and returns a C-contiguous,
/// aligned version of it: the input itself when it is both, else one copy.
inline FloatArray float_array(const py::handle& obj, const char* name, int columns) {
  if (!py::isinstance<py::array>(obj)) bad(std::string(name) + " must be a numpy float64 array");
  auto a = py::reinterpret_borrow<py::array>(obj);
  const bool want_2d = columns > 0;
  if (!a.dtype().is(py::dtype::of<double>()) || a.ndim() != (want_2d ? 2 : 1) ||
      (want_2d && a.shape(1) != columns)) {
    bad(std::string(name) + " must be a float64 array of shape " + (want_2d ? "(N, 2)" : "(N,)") + ", got " +
        describe(a));
  }
  auto c = FloatArray::ensure(a);
  // numpy makes contiguous views at any byte offset (a float64 view of a byte buffer sliced at 1); reading
  // one through a double* is undefined, so such input is copied into aligned storage first.
  const void* bytes = static_cast<const py::array&>(c).data();  // as bytes: a misaligned double* is no pointer
  if (reinterpret_cast<std::uintptr_t>(bytes) % alignof(double) != 0) {
    FloatArray aligned(std::vector<py::ssize_t>(c.shape(), c.shape() + c.ndim()));
    std::memcpy(aligned.mutable_data(), bytes, static_cast<std::size_t>(c.nbytes()));
    c = std::move(aligned);
  }
  const double* data = c.data();
  for (py::ssize_t k = 0; k < c.size(); ++k) {
    if (!std::isfinite(data[k])) bad(std::string(name) + " must not contain NaN or infinite values");
  }
  return c;
}

inline Eigen::Map<const ei::Centres> as_centres(const FloatArray& a) { return {a.data(), a.shape(0), 2}; }

inline Eigen::Map<const Eigen::VectorXd> as_vector(const FloatArray& a) { return {a.data(), a.shape(0)}; }

inline void check_radii(const FloatArray& radii, py::ssize_t rows, const char* name, const char* centres_name) {
  if (radii.shape(0) != rows) {
    bad(std::string(name) + " must have one entry per row of " + centres_name + " (" + std::to_string(rows) +
        "), got " + std::to_string(radii.shape(0)));
  }
  for (py::ssize_t k = 0; k < radii.size(); ++k) {
    if (radii.data()[k] < 0.0) bad(std::string(name) + " must be >= 0, got " + std::to_string(radii.data()[k]));
  }
}

/// Discs passed as centres (N, 2) and radii (N,), checked together.
struct DiscArrays {
  FloatArray centres, radii;
  Eigen::Map<const ei::Centres> centres_map() const { return as_centres(centres); }
  Eigen::Map<const Eigen::VectorXd> radii_map() const { return as_vector(radii); }
  py::ssize_t count() const { return centres.shape(0); }
};

inline DiscArrays disc_arrays(const py::handle& centres, const py::handle& radii, const char* centres_name,
                              const char* radii_name) {
  DiscArrays discs{float_array(centres, centres_name, 2), float_array(radii, radii_name, 0)};
  check_radii(discs.radii, discs.count(), radii_name, centres_name);
  return discs;
}

/// Discs copied out of the caller's centres (N, 2) and radii (N,) once checked: the bound Discs every geometry query
/// takes, owned so that no later write to the caller's arrays can undo the check.
struct Discs {
  ei::Centres centres;
  ei::Radii radii;
  py::ssize_t count() const { return radii.size(); }
};

inline Discs make_discs(const py::handle& centres, const py::handle& radii) {
  const auto checked = disc_arrays(centres, radii, "centres", "radii");
  return Discs{checked.centres_map(), checked.radii_map()};
}

inline ei::MapRect map_rect(double width, double height) {
  if (!std::isfinite(width) || width <= 0.0) bad("width must be a finite number > 0 (an empty map has none)");
  if (!std::isfinite(height) || height <= 0.0) bad("height must be a finite number > 0 (an empty map has none)");
  return ei::MapRect{width, height};
}

inline double finite_arg(double value, const char* name) {
  if (!std::isfinite(value)) bad(std::string(name) + " must be finite");
  return value;
}

inline ei::Vec2 point_arg(const std::pair<double, double>& p, const char* name) {
  if (!std::isfinite(p.first) || !std::isfinite(p.second)) bad(std::string(name) + " must be finite");
  return {p.first, p.second};
}

}  // namespace ei_bind
