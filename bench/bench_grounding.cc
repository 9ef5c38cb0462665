// Overhead of one VLM grounding call on our side, network excluded: building the stage's schema,
// preparing the observation image (decode, resize, re-encode), serializing the provider request
// with k in-context example images (base64), and parsing + re-validating the reply. Run on the
// largest problem of each ProDG domain, for the OpenAI and Gemini wire formats.
// Usage: bench_grounding [iterations] [examples]   (defaults 200, 3). Target: < 2 ms per call.
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <functional>
#include <iostream>
#include <sstream>
#include <string>
#include <vector>

#include "absl/strings/escaping.h"
#include "core/grounding/vlm/examples.h"
#include "core/grounding/vlm/image.h"
#include "core/grounding/vlm/provider.h"
#include "core/grounding/vlm/reply_parser.h"
#include "core/grounding/vlm/schema.h"
#include "core/pddl/pddl.h"
#include "nlohmann/json.hpp"

namespace {

using namespace symbolizer;
using nlohmann::json;

std::string Read(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

// Median wall time of `f` in microseconds.
double MedianMicros(int iterations, const std::function<void()>& f) {
  std::vector<double> t;
  f();  // warm-up
  for (int i = 0; i < iterations; ++i) {
    auto start = std::chrono::steady_clock::now();
    f();
    t.push_back(std::chrono::duration<double, std::micro>(std::chrono::steady_clock::now() - start)
                    .count());
  }
  std::sort(t.begin(), t.end());
  return t[t.size() / 2];
}

}  // namespace

int main(int argc, char** argv) {
  int iterations = argc > 1 ? std::max(1, std::atoi(argv[1])) : 200;
  int k = argc > 2 ? std::max(0, std::atoi(argv[2])) : 3;
  std::string root = std::string(SYMBOLIZER_SHARED_DIR) + "/data/prodg/";
  json rows = json::array();
  std::printf(
      "| domain | objects | provider | schema us | image us | request us | parse us | "
      "per call us | request KB |\n|---|---|---|---|---|---|---|---|---|\n");
  for (const char* name : {"blocksworld", "cooking", "hanoi"}) {
    std::string dir = root + name;
    auto domain = pddl::ParseDomain(Read(dir + "/domain.pddl"), "domain");
    if (!domain.ok()) {
      std::cerr << domain.status() << "\n";
      return 1;
    }
    Vocabulary vocabulary = domain->vocabulary();
    auto examples = vlm::LoadExamples(dir, 768);
    if (!examples.ok()) {
      std::cerr << examples.status() << "\n";
      return 1;
    }
    const vlm::Example* largest = &examples->examples[0];
    for (const vlm::Example& ex : examples->examples) {
      if (ex.objects.size() > largest->objects.size()) largest = &ex;
    }
    std::string raw_image = Read(dir + "/observations/" + largest->problem_name + ".jpg");
    Observation query;
    query.image = raw_image;
    std::vector<const vlm::Example*> chosen =
        vlm::SelectExamples(*examples, k, query, largest->problem_name, 1, false);
    const std::vector<Object>& objects = largest->objects;
    for (const char* provider_name : {"openai", "gemini"}) {
      vlm::ProviderSettings settings{provider_name, "http://127.0.0.1:1/v1", "model", "key", 0, 0,
                                     4096};
      auto provider = vlm::MakeProvider(settings);
      if (!provider.ok()) return 1;
      vlm::Dialect dialect = (*provider)->dialect();
      // Stage 2 (atoms) is the heaviest call: schema over the objects, k example turns.
      double schema_us = MedianMicros(iterations, [&] {
        auto parts = vlm::PlanAtomsSchemas(vocabulary, objects, dialect, false);
        if (!parts.ok() || parts->empty()) std::abort();
      });
      // Once per observation (shared by its stages): decode/validate, resize if needed, base64.
      double image_us = MedianMicros(iterations, [&] {
        auto prepared = vlm::PrepareImage(raw_image, 768);
        if (!prepared.ok() || absl::Base64Escape(prepared->bytes).empty()) std::abort();
      });
      auto parts = vlm::PlanAtomsSchemas(vocabulary, objects, dialect, false);
      auto prepared = vlm::PrepareImage(raw_image, 768);
      vlm::Prompt prompt;
      prompt.system = "system";
      prompt.schema_name = "atoms";
      prompt.schema = (*parts)[0].schema;
      for (const vlm::Example* ex : chosen) {
        vlm::Message user;
        user.parts = {vlm::TextPart("task text"),
                      vlm::ImagePart(ex->image, ex->mime_type, ex->image_base64)};
        vlm::Message answer;
        answer.assistant = true;
        answer.parts = {vlm::TextPart(
            vlm::AtomsAnswer(vocabulary, (*parts)[0].predicates, ex->atoms, false).dump())};
        prompt.messages.push_back(user);
        prompt.messages.push_back(answer);
      }
      vlm::Message q;
      q.parts = {vlm::TextPart("task text"), vlm::ImagePart(prepared->bytes, prepared->mime_type,
                                                            absl::Base64Escape(prepared->bytes))};
      prompt.messages.push_back(q);
      size_t request_bytes = 0;
      double request_us = MedianMicros(iterations, [&] {
        request_bytes = (*provider)->BuildRequest(prompt, false).body.size();
      });
      std::string reply =
          vlm::AtomsAnswer(vocabulary, (*parts)[0].predicates, largest->atoms, false).dump();
      double parse_us = MedianMicros(iterations, [&] {
        auto parsed = vlm::ParseAtomsReply(reply, vocabulary, objects, false);
        if (!parsed.ok() || parsed->atoms.empty()) std::abort();
      });
      // The image is prepared once per observation and shared by its two stages; count it whole.
      double total = schema_us + image_us + request_us + parse_us;
      std::printf("| %s | %zu | %s | %.1f | %.1f | %.1f | %.1f | %.1f | %.1f |\n", name,
                  objects.size(), provider_name, schema_us, image_us, request_us, parse_us, total,
                  request_bytes / 1024.0);
      rows.push_back({{"domain", name},
                      {"objects", objects.size()},
                      {"provider", provider_name},
                      {"examples", chosen.size()},
                      {"schema_us", schema_us},
                      {"image_us", image_us},
                      {"request_us", request_us},
                      {"parse_us", parse_us},
                      {"per_call_us", total},
                      {"request_bytes", request_bytes}});
    }
  }
  std::printf(
      "\n%s\n",
      json{{"bench", "grounding"}, {"iterations", iterations}, {"rows", rows}}.dump().c_str());
  return 0;
}
