// Conversions between numpy / bytes and the libraries' arrays, shared by the binding units.
// Bad input raises ValueError (py::value_error) with a one-line message; pg::Error from the
// libraries reaches Python as RuntimeError with the library's message.
#pragma once

#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <array>
#include <cmath>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "rollout/policy.h"
#include "scene/model.h"

namespace pg::py_binding {

namespace py = pybind11;
using DoubleArray = py::array_t<double, py::array::c_style | py::array::forcecast>;

// A float64 vector of exactly N elements (any array-like); ValueError naming `what` otherwise.
template <size_t N>
std::array<double, N> ToVector(const py::handle& x, const char* what, bool finite = true) {
  DoubleArray a;
  try {
    a = DoubleArray::ensure(x);
  } catch (...) {
    a = DoubleArray();
  }
  if (!a || a.ndim() != 1 || a.shape(0) != static_cast<py::ssize_t>(N)) {
    std::string shape = "not an array of numbers";
    if (a) {
      shape = "shape (";
      for (py::ssize_t i = 0; i < a.ndim(); ++i) shape += (i ? ", " : "") + std::to_string(a.shape(i));
      shape += a.ndim() == 1 ? ",)" : ")";
    }
    PyErr_Clear();
    throw py::value_error(std::string(what) + " must have shape (" + std::to_string(N) + ",), got " + shape);
  }
  std::array<double, N> v;
  for (size_t i = 0; i < N; ++i) {
    v[i] = a.data()[i];
    if (finite && !std::isfinite(v[i]))
      throw py::value_error(std::string(what) + "[" + std::to_string(i) + "] is " + std::to_string(v[i]) +
                            ": it must be finite");
  }
  return v;
}

inline std::vector<uint8_t> ToBytes(const py::handle& x, const char* what) {
  if (!py::isinstance<py::bytes>(x) && !py::isinstance<py::bytearray>(x) && !py::isinstance<py::memoryview>(x))
    throw py::value_error(std::string(what) + " must be bytes (from get_state() or a dataset keyframe)");
  PyObject* b = PyBytes_FromObject(x.ptr());  // bytes as is; a bytearray or memoryview copied
  if (!b) throw py::error_already_set();
  const auto owner = py::reinterpret_steal<py::object>(b);
  const auto* data = reinterpret_cast<const uint8_t*>(PyBytes_AS_STRING(b));
  return std::vector<uint8_t>(data, data + PyBytes_GET_SIZE(b));
}

inline py::bytes FromBytes(const std::vector<uint8_t>& b) {
  return py::bytes(reinterpret_cast<const char*>(b.data()), b.size());
}

// A numpy array owning `v` (moved, no copy) with the given shape.
template <class T>
py::array_t<T> Owned(std::vector<T>&& v, std::vector<py::ssize_t> shape) {
  auto* heap = new std::vector<T>(std::move(v));
  py::capsule owner(heap, [](void* p) { delete static_cast<std::vector<T>*>(p); });
  return py::array_t<T>(shape, heap->data(), owner);
}

// The learner's 22-d state (19 observation values, then the lamps as 0/1) and back.
inline py::array_t<double> StateArray(const rollout::Observation& o) {
  const auto s = rollout::StateVector(o);
  return py::array_t<double>(rollout::kStateDim, s.data());
}
// From a 22-d vector: the lamps must be 0 or 1.
inline rollout::Observation ObservationFrom(const py::handle& x, const char* what) {
  const auto v = ToVector<rollout::kStateDim>(x, what);
  rollout::Observation o;
  for (int i = 0; i < robot::kObsDim; ++i) o.state[i] = v[i];
  for (int k = 0; k < robot::kLampCount; ++k) {
    const double l = v[robot::kObsDim + k];
    if (l != 0 && l != 1)
      throw py::value_error(std::string(what) + "[" + std::to_string(robot::kObsDim + k) +
                            "] is a lamp and must be 0 or 1, got " + std::to_string(l));
    o.lights[k] = static_cast<uint8_t>(l);
  }
  return o;
}

// An H x W x 3 uint8 image (C-contiguous numpy array or anything convertible) into o.rgb
// (ValueError naming `what` for another shape or dtype).
inline void ImageInto(const py::handle& x, const char* what, rollout::Observation* o) {
  py::array a = py::array::ensure(x);
  if (!a || a.ndim() != 3 || a.shape(2) != 3 || a.shape(0) < 1 || a.shape(1) < 1)
    throw py::value_error(std::string(what) + " must be an H x W x 3 array");
  if (!a.dtype().is(py::dtype::of<uint8_t>())) throw py::value_error(std::string(what) + " must have dtype uint8");
  const auto c = py::array_t<uint8_t, py::array::c_style | py::array::forcecast>::ensure(a);
  o->rgb_height = static_cast<int>(c.shape(0));
  o->rgb_width = static_cast<int>(c.shape(1));
  o->rgb.assign(c.data(), c.data() + c.size());
}

// The PolicyFactory behind a playground.Policy (TypeError for anything else).
std::shared_ptr<rollout::PolicyFactory> FactoryOf(const py::handle& policy);
bool IsTrainedPolicy(const py::handle& policy);
// The run directory a playground.Policy was loaded from.
std::string PolicyDir(const py::handle& policy);
// A PolicyFactory over a Python policy (an object with act(obs) and optionally reset(goal, seed),
// or a callable obs -> action), borrowed: the caller keeps it alive while the factory is used.
// Each policy made holds its own deep copy of an object with reset() (sim.cpp: PythonPolicy).
std::shared_ptr<rollout::PolicyFactory> PythonFactory(PyObject* policy);
// Any of the above (TypeError otherwise).
std::shared_ptr<rollout::PolicyFactory> AnyFactory(const py::object& policy);
// The scene, loaded once per process.
std::shared_ptr<const scene::Model> SharedModel();

void BindEval(py::module_& m);

void BindSim(py::module_& m);
void BindData(py::module_& m);

}  // namespace pg::py_binding
