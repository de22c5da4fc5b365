#pragma once
// Numbers as the suites print them in tables and summaries.
#include <cmath>
#include <sstream>
#include <string>

namespace crushband::verification {

inline std::string number(double v, int digits) {
  if (std::isnan(v)) return "";
  std::ostringstream s;
  s.precision(digits);
  s << v;
  return s.str();
}

}  // namespace crushband::verification
