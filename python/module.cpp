// playground._core: the compiled half of the `playground` package (python/playground/ is the
// other). Errors: bad arguments raise ValueError; pg::Error from the libraries (damaged files,
// states that do not fit the model, ...) raises RuntimeError with the library's one-line message.
#include "convert.h"

PYBIND11_MODULE(_core, m) {
  m.doc() = "Playground's C++ core (rollout::Env, datasets, trained policies)";
  pg::py_binding::BindSim(m);
  pg::py_binding::BindData(m);
  pg::py_binding::BindEval(m);
}
