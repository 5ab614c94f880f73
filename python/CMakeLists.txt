# lnt's Python package: the pybind11 module lnt._lnt (lnt's C++ core, linked in)
# beside lnt/__init__.py and the plot script (lnt/share), assembled in
# BUILD/python/lnt, so that PYTHONPATH=BUILD/python imports it; `pip install
# ./python` builds the same (setup.py).
pybind11_add_module(lnt_python MODULE NO_EXTRAS src/module.cpp src/environments.cpp src/training.cpp src/policies.cpp)
set_target_properties(lnt_python PROPERTIES OUTPUT_NAME _lnt
  LIBRARY_OUTPUT_DIRECTORY ${LNT_PYTHON_PACKAGE_DIR}/lnt)
target_link_libraries(lnt_python PRIVATE lnt)
target_compile_options(lnt_python PRIVATE -Wall -Wextra)

set(package ${LNT_PYTHON_PACKAGE_DIR}/lnt)
add_custom_command(OUTPUT ${package}/__init__.py ${package}/share/lnt_plot.py
  COMMAND ${CMAKE_COMMAND} -E copy_if_different ${CMAKE_CURRENT_SOURCE_DIR}/lnt/__init__.py ${package}/__init__.py
  COMMAND ${CMAKE_COMMAND} -E copy_if_different ${PROJECT_SOURCE_DIR}/scripts/lnt_plot.py ${package}/share/lnt_plot.py
  DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/lnt/__init__.py ${PROJECT_SOURCE_DIR}/scripts/lnt_plot.py
  COMMENT "Assembling the Python package lnt in ${LNT_PYTHON_PACKAGE_DIR}")
add_custom_target(lnt_python_files ALL DEPENDS ${package}/__init__.py ${package}/share/lnt_plot.py)
add_dependencies(lnt_python lnt_python_files)
