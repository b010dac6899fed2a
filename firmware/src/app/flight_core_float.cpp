// FlightCore<float>: compiled once here.
#include "flight_core_impl.hpp"

namespace airtube::app {
template class FlightCore<float>;
}  // namespace airtube::app
