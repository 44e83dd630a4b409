// The one way JSON files are read (run configs, model.json, models.json, --config files, evaluation
// parts): a regular file, at most `max_bytes` (checked before reading: /dev/zero or a 100 MB file is
// refused, not read), nested at most `max_depth` arrays/objects deep (checked on the text before
// nlohmann's recursive parser and dump see it: 10^6 nested arrays used to overflow the stack), then
// parsed. Every failure is a one-line pg::Error naming the file.
#pragma once

#include <cstddef>
#include <string>

#include <nlohmann/json.hpp>

namespace pg {

constexpr size_t kMaxJsonBytes = 16u << 20;  // 16 MiB: the largest file we write is a few KB
constexpr int kMaxJsonDepth = 64;

// The file's bytes, after the regular-file, size and depth checks (and a full parse).
std::string ReadJsonText(const std::string& path, size_t max_bytes = kMaxJsonBytes, int max_depth = kMaxJsonDepth);
// The file parsed (ordered: keys in file order).
nlohmann::ordered_json ReadJsonFile(const std::string& path, size_t max_bytes = kMaxJsonBytes,
                                    int max_depth = kMaxJsonDepth);
// Text from elsewhere (an option, a string in memory), with the same depth check; `where` names it.
nlohmann::ordered_json ParseJsonText(const std::string& text, const std::string& where, int max_depth = kMaxJsonDepth);
// Throws "<where>: nested deeper than N levels" when arrays/objects nest deeper than max_depth
// (brackets inside strings do not count).
void CheckJsonDepth(const std::string& text, const std::string& where, int max_depth = kMaxJsonDepth);

// Sealed JSON files (a run's config.json, model.json): the object's last key "content_hash" is the
// hash (core/hash.h) of the object's compact dump without that key, so a one-digit edit of any value
// is refused on load naming the file. SealJson returns the pretty text (2-space indent, final newline)
// of `j` with the hash appended; CheckJsonSeal throws "<path>: ..." when the key is missing (files
// written before seals: refused, the run must be redone) or the hash differs, and returns `j`
// without the key.
std::string SealJson(nlohmann::ordered_json j);
nlohmann::ordered_json CheckJsonSeal(nlohmann::ordered_json j, const std::string& path);

// A regular file's bytes, at most max_bytes (checked before reading). Throws naming the file when
// it is missing, not a regular file (a directory, a device) or too large.
std::string ReadRegularFile(const std::string& path, size_t max_bytes);

}  // namespace pg
