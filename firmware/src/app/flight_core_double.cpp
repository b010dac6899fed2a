// FlightCore<double>: compiled once here.
#include "flight_core_impl.hpp"

namespace airtube::app {
template class FlightCore<double>;
}  // namespace airtube::app
