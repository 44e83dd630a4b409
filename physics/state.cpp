#include "physics/state.h"

#include <cmath>
#include <cstring>
#include <sstream>
#include <type_traits>

#include "core/error.h"
#include "core/hash.h"

namespace pg::physics {

// Adding a member to one of these structs without adding it to its Visit() list must not pass
// silently: update the size here after updating the list.
static_assert(sizeof(Transform) == 12 * 8);
static_assert(sizeof(RigidState) == 2 * sizeof(Transform) + 12 * 8);
static_assert(sizeof(ContactPoint) == 21 * 8 + 14 * 8 + 6 * 4);
static_assert(sizeof(Manifold) == 8 + sizeof(std::vector<ContactPoint>));
static_assert(sizeof(State) == 240);  // step, 7 vectors, actions_clipped, rng

namespace {

template <class T>
struct IsVector : std::false_type {};
template <class T, class A>
struct IsVector<std::vector<T, A>> : std::true_type {};
template <class T>
struct IsArray : std::false_type {};
template <class T, size_t N>
struct IsArray<std::array<T, N>> : std::true_type {};

// Walks every scalar of a state in list order, calling f(path, scalar&).
template <class F>
struct Walker {
  F f;
  std::string prefix;
  template <class T>
  void operator()(const char* name, T& value) {
    Walk(prefix.empty() ? std::string(name) : prefix + "." + name, value);
  }
  template <class T>
  void Walk(const std::string& path, T& value) {
    using U = std::remove_const_t<T>;
    if constexpr (std::is_arithmetic_v<U>) {
      f(path, value);
    } else if constexpr (IsArray<U>::value) {
      for (size_t i = 0; i < value.size(); ++i) Walk(path + "[" + std::to_string(i) + "]", value[i]);
    } else if constexpr (IsVector<U>::value) {
      f.Size(path, value);
      for (size_t i = 0; i < value.size(); ++i) Walk(path + "[" + std::to_string(i) + "]", value[i]);
    } else {
      Walker<F&> inner{f, path};
      U::Visit(value, inner);
    }
  }
};

// Fast walker without paths (hashing and serialization run every step).
template <class F>
struct FastWalker {
  F& f;
  template <class T>
  void operator()(const char*, T& value) { Walk(value); }
  template <class T>
  void Walk(T& value) {
    using U = std::remove_const_t<T>;
    if constexpr (std::is_arithmetic_v<U>) {
      f.Scalar(value);
    } else if constexpr (IsArray<U>::value) {
      for (auto& x : value) Walk(x);
    } else if constexpr (IsVector<U>::value) {
      f.Size(value.size());
      if constexpr (std::is_arithmetic_v<typename U::value_type>) {
        f.Block(value.data(), value.size());
      } else {
        for (auto& x : value) Walk(x);
      }
    } else {
      U::Visit(value, *this);
    }
  }
};

struct ByteWriter {
  std::vector<uint8_t>* out;
  template <class T>
  void Scalar(const T& v) {
    const size_t n = out->size();
    out->resize(n + sizeof(T));
    std::memcpy(out->data() + n, &v, sizeof(T));
  }
  template <class T>
  void Block(const T* p, size_t count) {
    const size_t n = out->size();
    out->resize(n + sizeof(T) * count);
    if (count) std::memcpy(out->data() + n, p, sizeof(T) * count);
  }
  void Size(size_t s) { Scalar(static_cast<uint32_t>(s)); }
};

struct HashWriter {
  Hasher h;
  template <class T>
  void Scalar(const T& v) { h.Bytes(&v, sizeof(T)); }
  template <class T>
  void Block(const T* p, size_t count) { h.Bytes(p, sizeof(T) * count); }
  void Size(size_t s) {
    const uint32_t n = static_cast<uint32_t>(s);
    h.Bytes(&n, 4);
  }
};

struct ByteReader {
  const std::vector<uint8_t>& in;
  size_t pos;
  const std::string& where;
  std::string path;
  void Need(size_t n) {
    if (pos + n > in.size()) Fail(where, "state bytes truncated at offset " + std::to_string(pos));
  }
  template <class T>
  void Scalar(T& v) {
    Need(sizeof(T));
    std::memcpy(&v, in.data() + pos, sizeof(T));
    pos += sizeof(T);
    if constexpr (std::is_floating_point_v<T>) {
      if (!std::isfinite(v)) Fail(where, "state contains a non-finite number at offset " + std::to_string(pos - sizeof(T)));
    }
  }
  template <class T>
  void Block(T* p, size_t count) {
    for (size_t i = 0; i < count; ++i) Scalar(p[i]);
  }
  template <class Vec>
  void Size(Vec& v) {
    uint32_t n = 0;
    Scalar(n);
    if (n > in.size()) Fail(where, "state has an implausible array length " + std::to_string(n));
    v.resize(n);
  }
};

// Reader needs the vector itself to resize; adapt FastWalker for it.
struct ReadWalker {
  ByteReader& r;
  template <class T>
  void operator()(const char*, T& value) { Walk(value); }
  template <class T>
  void Walk(T& value) {
    if constexpr (std::is_arithmetic_v<T>) {
      r.Scalar(value);
    } else if constexpr (IsArray<T>::value) {
      for (auto& x : value) Walk(x);
    } else if constexpr (IsVector<T>::value) {
      r.Size(value);
      for (auto& x : value) Walk(x);
    } else {
      T::Visit(value, *this);
    }
  }
};

struct Flat {
  std::vector<std::pair<std::string, std::vector<uint8_t>>> items;
  template <class T>
  void operator()(const std::string& path, const T& v) {
    std::vector<uint8_t> b(sizeof(T));
    std::memcpy(b.data(), &v, sizeof(T));
    items.emplace_back(path, std::move(b));
  }
  template <class Vec>
  void Size(const std::string& path, const Vec& v) {
    (*this)(path + ".size", static_cast<uint32_t>(v.size()));
  }
};

Flat Flatten(const State& s) {
  Walker<Flat> w{Flat{}, ""};
  State::Visit(s, w);
  return w.f;
}

}  // namespace

uint64_t Hash(const State& s) {
  HashWriter hw;
  FastWalker<HashWriter> w{hw};
  State::Visit(s, w);
  return hw.h.Digest();
}

std::vector<uint8_t> Serialize(const State& s) {
  std::vector<uint8_t> out;
  out.reserve(4096);
  ByteWriter bw{&out};
  bw.Scalar(kStateMagic);
  bw.Scalar(kStateVersion);
  FastWalker<ByteWriter> w{bw};
  State::Visit(s, w);
  return out;
}

State Deserialize(const std::vector<uint8_t>& bytes, const scene::Model& model, const std::string& where) {
  ByteReader r{bytes, 0, where, ""};
  uint32_t magic = 0, version = 0;
  r.Scalar(magic);
  if (magic != kStateMagic) Fail(where, "not a serialized playground state (bad magic)");
  r.Scalar(version);
  if (version != kStateVersion)
    Fail(where, "state version " + std::to_string(version) + " is not supported (expected " + std::to_string(kStateVersion) + ")");
  State s;
  ReadWalker w{r};
  State::Visit(s, w);
  if (r.pos != bytes.size()) Fail(where, "state has " + std::to_string(bytes.size() - r.pos) + " trailing bytes");
  CheckShape(s, model, where);
  return s;
}

void CheckShape(const State& s, const scene::Model& model, const std::string& where) {
  auto expect = [&](const char* field, size_t got, size_t want) {
    if (got != want) Fail(where, std::string("state field ") + field + " has " + std::to_string(got) + " entries, the model needs " + std::to_string(want));
  };
  expect("q", s.q.size(), model.num_dofs);
  expect("qd", s.qd.size(), model.num_dofs);
  expect("rigid", s.rigid.size(), model.num_free);
  expect("motor_target", s.motor_target.size(), model.motors.size());
  expect("button_down", s.button_down.size(), model.buttons.size());
  expect("light_on", s.light_on.size(), model.buttons.size());
  expect("presses", s.presses.size(), model.buttons.size());
}

bool Equal(const State& a, const State& b) { return Serialize(a) == Serialize(b); }

std::string FirstDifference(const State& a, const State& b) {
  const Flat fa = Flatten(a), fb = Flatten(b);
  const size_t n = std::min(fa.items.size(), fb.items.size());
  for (size_t i = 0; i < n; ++i) {
    if (fa.items[i].first != fb.items[i].first) return fa.items[i].first + " / " + fb.items[i].first;
    if (fa.items[i].second != fb.items[i].second) return fa.items[i].first;
  }
  if (fa.items.size() != fb.items.size()) return "(length)";
  return "";
}

}  // namespace pg::physics
