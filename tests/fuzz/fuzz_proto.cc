// The proto converters on wire bytes as a hostile peer sends them: the first
// byte picks the message (TaskInfo, ExpandResponse, PlanRequest, PlanResponse,
// State), the rest is parsed as it and converted with the checks the services
// and clients rely on.
#include <cstddef>
#include <cstdint>
#include <vector>

#include "proto/convert/convert.h"
#include "tests/fuzz/fuzz_common.h"

namespace {

template <typename Message>
bool Parse(absl::string_view bytes, Message& message) {
  return message.ParseFromArray(bytes.data(), static_cast<int>(bytes.size()));
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace symbolizer;
  if (size < 2) return 0;
  const absl::string_view bytes = fuzz::Bytes(data + 2, size - 2);
  const size_t small = data[1] % 8;  // parents, words, actions of an ExpandResponse check
  switch (data[0] % 5) {
    case 0: {
      v1::TaskInfo wire;
      if (!Parse(bytes, wire)) return 0;
      absl::StatusOr<TaskInfo> info = convert::FromProto(wire);
      if (info.ok()) {
        (void)info->vocabulary.Validate();
        (void)info->AtomsOf(info->initial.view());
      }
      break;
    }
    case 1: {
      v1::ExpandResponse wire;
      if (!Parse(bytes, wire)) return 0;
      ExpandResult out;
      const size_t words = small % 3 + 1;
      // Atoms that leave some padding in the last word.
      const convert::TaskBounds bounds{words * 64 - small % 7, small + 1};
      if (convert::FromProto(wire, small, bounds, out).ok()) {
        v1::ExpandResponse back;
        convert::ToProto(out, &back);
      }
      // As flips against parents with every other bit set.
      const std::vector<uint64_t> bits(words, 0xaaaaaaaaaaaaaaaa);
      const std::vector<StateView> parents(small, StateView{bits, ""});
      out.Clear(words);
      (void)convert::AppendFromProto(wire, small, bounds, out, parents);
      break;
    }
    case 2: {
      v1::PlanRequest wire;
      if (Parse(bytes, wire)) (void)convert::FromProto(wire);
      break;
    }
    case 3: {
      v1::PlanResponse wire;
      if (Parse(bytes, wire)) (void)convert::FromProto(wire);
      break;
    }
    default: {
      v1::State wire;
      if (Parse(bytes, wire)) (void)convert::FromProto(wire, small);
      break;
    }
  }
  return 0;
}
