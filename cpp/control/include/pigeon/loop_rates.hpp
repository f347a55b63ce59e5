// The rates of the onboard loops: the body-rate loop, the attitude loop and the law. The
// simulator divides its physics rate by them; the runtime's periodic loops run at them.
#pragma once

namespace pigeon {

constexpr int kRateLoopHz = 250;
constexpr int kAttitudeLoopHz = 50;
constexpr int kLawLoopHz = 20;

}  // namespace pigeon
