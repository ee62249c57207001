#pragma once

// Dense row-major float matrix: the storage every engine buffer uses. 64-byte aligned so
// that oneDNN's kernels and our vectorized loops start on a cache line.

#include <cstddef>
#include <memory>

namespace metapg {

class Matrix {
 public:
  static constexpr size_t kAlignment = 64;

  Matrix() = default;
  // Zero-initialized rows x cols.
  Matrix(int rows, int cols);

  Matrix(const Matrix& other);
  Matrix& operator=(const Matrix& other);
  Matrix(Matrix&& other) noexcept;
  Matrix& operator=(Matrix&& other) noexcept;
  ~Matrix() = default;

  int rows() const { return rows_; }
  int cols() const { return cols_; }
  size_t size() const { return static_cast<size_t>(rows_) * static_cast<size_t>(cols_); }
  size_t capacity() const { return capacity_; }

  float* data() { return data_.get(); }
  const float* data() const { return data_.get(); }

  float& at(int r, int c) { return data_[static_cast<size_t>(r) * cols_ + c]; }
  float at(int r, int c) const { return data_[static_cast<size_t>(r) * cols_ + c]; }

  // Changes the shape; reallocates (zeroed) only when the capacity must grow. Contents are
  // unspecified after a resize that changes the shape.
  void Resize(int rows, int cols);
  void SetZero();

 private:
  struct AlignedDeleter {
    void operator()(float* p) const;
  };

  // Allocates capacity_ zeroed floats.
  void Allocate(size_t capacity);

  int rows_ = 0;
  int cols_ = 0;
  size_t capacity_ = 0;
  std::unique_ptr<float[], AlignedDeleter> data_;
};

}  // namespace metapg
