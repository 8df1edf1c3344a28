#pragma once
// XXH3 from Debian's libxxhash-dev, used inline (nothing to link).
// GCC 12 reports -Wmaybe-uninitialized inside its own AVX-512 intrinsics
// when they are inlined into xxHash (a known false positive of the headers).
#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
#endif
#define XXH_INLINE_ALL
#include <xxhash.h>
#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC diagnostic pop
#endif
