#pragma once
// The `model` entry of the Python controllers' params (enmpc.Controller, enmpc.FcsMpc): a dict
// of enmpc_motor fields, each missing one kept from the defaults.

#include <pybind11/pybind11.h>

#include "enmpc/enmpc.h"

namespace enmpc_python {

inline double dict_number(const pybind11::dict& d, const char* key, double fallback) {
  return d.contains(key) ? d[key].cast<double>() : fallback;
}

inline enmpc_motor motor_from(const pybind11::dict& m, const enmpc_motor& defaults) {
  const enmpc_motor& p = defaults;
  return {dict_number(m, "Rs", p.Rs), dict_number(m, "Rr", p.Rr), dict_number(m, "Ls", p.Ls),
          dict_number(m, "Lr", p.Lr), dict_number(m, "Lm", p.Lm), dict_number(m, "h", p.h),
          dict_number(m, "M", p.M),   dict_number(m, "D", p.D),   dict_number(m, "np", p.np)};
}

}  // namespace enmpc_python
