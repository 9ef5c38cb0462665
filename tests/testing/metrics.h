// Reading a server's metrics the way a Prometheus scrape would.
#ifndef SYMBOLIZER_TESTS_TESTING_METRICS_H_
#define SYMBOLIZER_TESTS_TESTING_METRICS_H_

#include <map>
#include <string>

#include "prometheus/metric_family.h"
#include "server/common/metrics.h"

namespace symbolizer::testing {

// The sum over the series of family `name` whose labels include all of `labels`: counter and
// gauge values, histogram sample counts (0 when there is none yet).
inline double MetricValue(const server::Metrics& metrics, const std::string& name,
                          const std::map<std::string, std::string>& labels = {}) {
  double total = 0;
  for (const prometheus::MetricFamily& family : metrics.registry()->Collect()) {
    if (family.name != name) continue;
    for (const prometheus::ClientMetric& m : family.metric) {
      size_t matched = 0;
      for (const prometheus::ClientMetric::Label& label : m.label) {
        auto it = labels.find(label.name);
        matched += it != labels.end() && it->second == label.value;
      }
      if (matched != labels.size()) continue;
      switch (family.type) {
        case prometheus::MetricType::Gauge:
          total += m.gauge.value;
          break;
        case prometheus::MetricType::Histogram:
          total += static_cast<double>(m.histogram.sample_count);
          break;
        default:
          total += m.counter.value;
      }
    }
  }
  return total;
}

}  // namespace symbolizer::testing

#endif  // SYMBOLIZER_TESTS_TESTING_METRICS_H_
