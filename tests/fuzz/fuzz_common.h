// Shared by the fuzz targets: the blocksworld vocabulary and objects the
// decoders check their input against, and the input as a string_view.
#ifndef SYMBOLIZER_TESTS_FUZZ_FUZZ_COMMON_H_
#define SYMBOLIZER_TESTS_FUZZ_FUZZ_COMMON_H_

#include <cstddef>
#include <cstdint>
#include <vector>

#include "absl/strings/string_view.h"
#include "core/task/vocabulary.h"

namespace symbolizer::fuzz {

inline absl::string_view Bytes(const uint8_t* data, size_t size) {
  return absl::string_view(reinterpret_cast<const char*>(data), size);
}

inline const Vocabulary& Blocks() {
  static const Vocabulary* vocabulary = [] {
    auto* v = new Vocabulary;
    v->domain_name = "blocks";
    v->types = {TypeDef{"block", {}}};
    v->predicates = {PredicateDef{"on", {Parameter{"?x", "block"}, Parameter{"?y", "block"}}},
                     PredicateDef{"clear", {Parameter{"?x", "block"}}},
                     PredicateDef{"handempty", {}}};
    v->actions = {ActionDef{"stack", {Parameter{"?x", "block"}, Parameter{"?y", "block"}}}};
    return v;
  }();
  return *vocabulary;
}

inline const std::vector<Object>& BlockObjects() {
  static const auto* objects =
      new std::vector<Object>{Object{"a", "block"}, Object{"b", "block"}, Object{"c", "block"}};
  return *objects;
}

}  // namespace symbolizer::fuzz

#endif  // SYMBOLIZER_TESTS_FUZZ_FUZZ_COMMON_H_
