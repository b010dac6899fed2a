// FlightComputer<float>: compiled once here.
#include "flight_computer_impl.hpp"

namespace airtube::app {
template class FlightComputer<float>;
}  // namespace airtube::app
