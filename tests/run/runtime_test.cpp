// The process settings' reports: the BLAS, and OpenBLAS's kernels with who chose them.
#include "lnt/run/runtime.hpp"

#include <gtest/gtest.h>

#include <cstdlib>
#include <optional>
#include <string>

namespace lnt {
namespace {

// Sets an environment variable for one scope, and puts back what was there.
class ScopedVariable {
 public:
  ScopedVariable(const char* name, const char* value) : name_(name) {
    if (const char* old = std::getenv(name)) old_ = old;
    if (value)
      setenv(name, value, 1);
    else
      unsetenv(name);
  }
  ~ScopedVariable() {
    if (old_)
      setenv(name_, old_->c_str(), 1);
    else
      unsetenv(name_);
  }

 private:
  const char* name_;
  std::optional<std::string> old_;
};

TEST(Runtime, NamesTheBlasItsKernelsAndWhoChoseThem) {
  const std::string backend = blas_backend(), kernel = blas_kernel();
  if (backend != "openblas") {
    EXPECT_TRUE(kernel.empty());
    EXPECT_EQ(describe_blas(), backend);
    return;
  }
  ASSERT_FALSE(kernel.empty());  // OpenBLAS names the kernels it loaded
  {
    ScopedVariable unset("OPENBLAS_CORETYPE", nullptr);
    EXPECT_EQ(describe_blas(), "openblas, " + kernel + " kernels");
  }
  {
    // the report reads the environment when it is made (the kernels are those OpenBLAS loaded)
    ScopedVariable chosen("OPENBLAS_CORETYPE", "Haswell");
    EXPECT_EQ(describe_blas(), "openblas, " + kernel + " kernels (as OPENBLAS_CORETYPE says)");
  }
}

}  // namespace
}  // namespace lnt
