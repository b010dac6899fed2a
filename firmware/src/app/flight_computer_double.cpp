// FlightComputer<double>: compiled once here.
#include "flight_computer_impl.hpp"

namespace airtube::app {
template class FlightComputer<double>;
}  // namespace airtube::app
