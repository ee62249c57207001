#include "metapg/tensor/matrix.h"

#include <cstdlib>
#include <cstring>
#include <new>

#include "metapg/core/check.h"

namespace metapg {

void Matrix::AlignedDeleter::operator()(float* p) const { std::free(p); }

Matrix::Matrix(int rows, int cols) : rows_(rows), cols_(cols) {
  METAPG_CHECK(rows >= 0 && cols >= 0) << "shape " << rows << "x" << cols;
  Allocate(size());
}

Matrix::Matrix(const Matrix& other) : rows_(other.rows_), cols_(other.cols_) {
  Allocate(other.size());
  if (size() > 0) std::memcpy(data_.get(), other.data_.get(), size() * sizeof(float));
}

Matrix& Matrix::operator=(const Matrix& other) {
  if (this == &other) return *this;
  Resize(other.rows_, other.cols_);
  if (size() > 0) std::memcpy(data_.get(), other.data_.get(), size() * sizeof(float));
  return *this;
}

Matrix::Matrix(Matrix&& other) noexcept
    : rows_(other.rows_),
      cols_(other.cols_),
      capacity_(other.capacity_),
      data_(std::move(other.data_)) {
  other.rows_ = other.cols_ = 0;
  other.capacity_ = 0;
}

Matrix& Matrix::operator=(Matrix&& other) noexcept {
  if (this == &other) return *this;
  rows_ = other.rows_;
  cols_ = other.cols_;
  capacity_ = other.capacity_;
  data_ = std::move(other.data_);
  other.rows_ = other.cols_ = 0;
  other.capacity_ = 0;
  return *this;
}

void Matrix::Resize(int rows, int cols) {
  METAPG_CHECK(rows >= 0 && cols >= 0) << "shape " << rows << "x" << cols;
  rows_ = rows;
  cols_ = cols;
  if (size() > capacity_) Allocate(size());
}

void Matrix::SetZero() {
  if (size() > 0) std::memset(data_.get(), 0, size() * sizeof(float));
}

void Matrix::Allocate(size_t capacity) {
  if (capacity == 0) {
    data_.reset();
    capacity_ = 0;
    return;
  }
  // aligned_alloc needs a size that is a multiple of the alignment.
  const size_t per_line = kAlignment / sizeof(float);
  const size_t rounded = (capacity + per_line - 1) / per_line * per_line;
  void* p = std::aligned_alloc(kAlignment, rounded * sizeof(float));
  if (p == nullptr) throw std::bad_alloc();
  std::memset(p, 0, rounded * sizeof(float));
  data_.reset(static_cast<float*>(p));
  capacity_ = rounded;
}

}  // namespace metapg
