// MpcController<double>: compiled once here (one scalar per file keeps builds parallel).
#include "mpc_controller_impl.hpp"

namespace airtube::control {

template class MpcController<double>;

}  // namespace airtube::control
