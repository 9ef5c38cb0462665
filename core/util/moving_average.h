// The moving average both ends of Expand keep of what calls cost (the simulator per task, the
// client per search): each new sample weighs a quarter, so recent calls count most, as a
// search's states can grow costlier as it goes deeper.
#ifndef SYMBOLIZER_CORE_UTIL_MOVING_AVERAGE_H_
#define SYMBOLIZER_CORE_UTIL_MOVING_AVERAGE_H_

namespace symbolizer {

// `average` after `sample`; a negative `average` means no sample yet.
inline double MovingAverage(double average, double sample) {
  return average < 0 ? sample : 0.75 * average + 0.25 * sample;
}

}  // namespace symbolizer

#endif  // SYMBOLIZER_CORE_UTIL_MOVING_AVERAGE_H_
