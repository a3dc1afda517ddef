#pragma once
// Test helpers: a temporary folder removed at the end, small files written into it (TempDir,
// tests/temp_dir.hpp), and zips made with libzip (deflated, any entry name, so that crafted
// archives can be tested).
#include <zip.h>

#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "temp_dir.hpp"

namespace trenchtrace::testing {

// Writes a zip at `path` with the given (name, content) entries, deflated.
inline void writeZip(const std::string& path, const std::vector<std::pair<std::string, std::string>>& entries) {
  int err = 0;
  zip_t* za = zip_open(path.c_str(), ZIP_CREATE | ZIP_TRUNCATE, &err);
  if (!za) throw std::runtime_error("cannot create " + path);
  for (const auto& [name, content] : entries) {
    zip_source_t* src = zip_source_buffer(za, content.data(), content.size(), 0);
    if (!src || zip_file_add(za, name.c_str(), src, ZIP_FL_OVERWRITE | ZIP_FL_ENC_UTF_8) < 0) {
      if (src) zip_source_free(src);
      zip_discard(za);
      throw std::runtime_error("cannot add " + name);
    }
  }
  if (zip_close(za) != 0) throw std::runtime_error("cannot write " + path);
}

}  // namespace trenchtrace::testing
