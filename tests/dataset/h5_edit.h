// Test helper: edit a valid dataset file with the HDF5 C API to make it invalid in one precise
// way, then re-seal it (as an edit on purpose would be) so that the reader's structural checks,
// not the seal, are what catch the change.
#pragma once

#include <functional>
#include <string>
#include <vector>

#include <H5Cpp.h>
#include <catch2/catch.hpp>

#include "dataset/dataset.h"

namespace pg::test {

inline void EditH5(const std::string& path, const std::function<void(hid_t)>& f) {
  H5::Exception::dontPrint();
  const hid_t file = H5Fopen(path.c_str(), H5F_ACC_RDWR, H5P_DEFAULT);
  REQUIRE(file >= 0);
  f(file);
  REQUIRE(H5Fclose(file) >= 0);
  dataset::Seal(path, path);
}

// Replaces (or creates) dataset `obj` with one of shape `dims` and HDF5 type `type`, filled with
// `data` (zeros if null).
inline void ReplaceH5(hid_t file, const std::string& obj, std::vector<hsize_t> dims, hid_t type,
                      const void* data = nullptr) {
  if (H5Lexists(file, obj.c_str(), H5P_DEFAULT) > 0) REQUIRE(H5Ldelete(file, obj.c_str(), H5P_DEFAULT) >= 0);
  const hid_t space = H5Screate_simple(static_cast<int>(dims.size()), dims.data(), nullptr);
  const hid_t d = H5Dcreate2(file, obj.c_str(), type, space, H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
  REQUIRE(d >= 0);
  hsize_t n = 1;
  for (auto x : dims) n *= x;
  std::vector<char> zeros(n * H5Tget_size(type), 0);
  REQUIRE(H5Dwrite(d, type, H5S_ALL, H5S_ALL, H5P_DEFAULT, data ? data : zeros.data()) >= 0);
  H5Dclose(d);
  H5Sclose(space);
}

}  // namespace pg::test
