#pragma once
// Rounds a product on its own, so the compiler cannot fuse it with the following add into one
// FMA. GCC contracts a*b+c whenever the target has FMA (always on aarch64, with -march=native on
// x86), even in ISO mode; numpy/scipy round twice, and bit-parity needs the same.
namespace pipescan::core::detail {

inline double rounded_product(double a, double b) {
  double p = a * b;
#if defined(__GNUC__) && (defined(__x86_64__) || defined(__i386__))
  asm("" : "+x"(p));
#elif defined(__GNUC__) && defined(__aarch64__)
  asm("" : "+w"(p));
#endif
  return p;
}

}  // namespace pipescan::core::detail
