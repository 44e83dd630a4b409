// Test helper: edit a valid dataset file with the HDF5 C API to make it invalid in one precise
// way, then re-seal it (as an edit on purpose would be) so that the reader's structural checks,
// not the seal, are what catch the change.
#pragma once

#include <functional>
#include <string>

#include <H5Cpp.h>
#include <catch2/catch.hpp>

#include "learning/dataset.h"

namespace pg::test {

inline void EditH5(const std::string& path, const std::function<void(hid_t)>& f) {
  H5::Exception::dontPrint();
  const hid_t file = H5Fopen(path.c_str(), H5F_ACC_RDWR, H5P_DEFAULT);
  REQUIRE(file >= 0);
  f(file);
  REQUIRE(H5Fclose(file) >= 0);
  learning::Seal(path, path);
}

}  // namespace pg::test
