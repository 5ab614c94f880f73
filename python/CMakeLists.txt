# lnt's Python package: the pybind11 module lnt._lnt (lnt's C++ core, linked in)
# beside lnt/__init__.py, assembled in BUILD/python/lnt, so that
# PYTHONPATH=BUILD/python imports it; `pip install ./python` builds the same.
pybind11_add_module(lnt_python MODULE NO_EXTRAS src/module.cpp src/environments.cpp src/training.cpp src/policies.cpp)
set_target_properties(lnt_python PROPERTIES OUTPUT_NAME _lnt
  LIBRARY_OUTPUT_DIRECTORY ${LNT_PYTHON_PACKAGE_DIR}/lnt)
target_link_libraries(lnt_python PRIVATE lnt)
target_compile_options(lnt_python PRIVATE -Wall -Wextra)
add_custom_command(TARGET lnt_python POST_BUILD
  COMMAND ${CMAKE_COMMAND} -E copy_if_different ${CMAKE_CURRENT_SOURCE_DIR}/lnt/__init__.py
          ${LNT_PYTHON_PACKAGE_DIR}/lnt/__init__.py
  COMMENT "Assembling the Python package lnt in ${LNT_PYTHON_PACKAGE_DIR}")
