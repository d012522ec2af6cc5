#pragma once
// The sparse LDL' of sparse_ldl.hpp behind Ipopt's MA27 interface: Debian's
// Ipopt 3.11 is built without HSL but loads MA27 at run time, and
// LSL_setMA27 hands it these entry points instead of a library's. With
// linear_solver = ma27 Ipopt then factorises its KKT systems with them.

namespace wolf::detail {

// Registers the entry points with Ipopt (once per process; thread-safe).
void register_ldl_as_ma27();

}  // namespace wolf::detail
