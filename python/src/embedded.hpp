// The lnt binary's Python, for a config's env.python (embedded.cpp).
#pragma once

namespace lnt::python {

// Install the importer of env.python ("package.module:Factory") that starts an interpreter in this process.
void install_embedded_python();

}  // namespace lnt::python
