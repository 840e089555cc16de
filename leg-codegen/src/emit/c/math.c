/* The floating-point functions the generated C kernels call, written into each kernel's .c
 * file so that a freestanding build links nothing else. Each block below is one function,
 * emitted when a kernel needs it (with the blocks it names after "needs").
 *
 * They compute the same bits as the Rust kernels' functions: leg-math's sine and cosine (the
 * reductions and polynomials of fdlibm for f64 and of Cephes for f32), and the `libm` crate's
 * (a port of musl's) for the rest, themselves derived from FreeBSD's msun:
 *
 *   Copyright (C) 1993 by Sun Microsystems, Inc. All rights reserved.
 *   Developed at SunPro, a Sun Microsystems, Inc. business.
 *   Permission to use, copy, modify, and distribute this software is freely granted,
 *   provided that this notice is preserved.
 *
 *   Conversion to float by Ian Lance Taylor, Cygnus Support, ian@cygnus.com (the f32
 *   functions of msun); musl libc: Copyright © 2005-2020 Rich Felker, et al. (MIT).
 *
 * The square roots are correctly rounded: SSE2's instruction on x86-64 and VSQRT.F32 on an
 * ARM with a single-precision FPU (a Cortex-M4F), else a digit-by-digit integer square root;
 * each gives the one correctly rounded result.
 * Define LEG_SOFT_MATH to use the integer version everywhere.
 *
 * Inlined where leg-math's functions are #[inline(always)], and the rare paths (huge
 * arguments, cancellation near a multiple of π/2) kept out of line where its are #[cold], so
 * that a kernel's straight line stays straight and its registers stay its own; except when
 * optimising for size (-Os), as firmware is built, where each function is kept once.
 */
#if (defined(__GNUC__) || defined(__clang__)) && defined(__OPTIMIZE_SIZE__)
/* -Os: one copy of each, called; the compiler's choice. */
#define LEG_ALWAYS_INLINE static inline
#define LEG_COLD static __attribute__((noinline, cold))
#elif defined(__GNUC__) || defined(__clang__)
#define LEG_ALWAYS_INLINE static inline __attribute__((always_inline))
#define LEG_COLD static __attribute__((noinline, cold))
#else
#define LEG_ALWAYS_INLINE static inline
#define LEG_COLD static
#endif

/*@ bits64 */
static inline uint64_t leg_bits64(double x) {
    union { double f; uint64_t u; } v;
    v.f = x;
    return v.u;
}

static inline double leg_from_bits64(uint64_t u) {
    union { double f; uint64_t u; } v;
    v.u = u;
    return v.f;
}
/*@ end */

/*@ bits32 */
static inline uint32_t leg_bits32(float x) {
    union { float f; uint32_t u; } v;
    v.f = x;
    return v.u;
}

static inline float leg_from_bits32(uint32_t u) {
    union { float f; uint32_t u; } v;
    v.u = u;
    return v.f;
}
/*@ end */

/*@ fabs64 needs bits64 */
static inline double leg_fabs64(double x) {
    return leg_from_bits64(leg_bits64(x) & 0x7fffffffffffffffULL);
}
/*@ end */

/*@ fabs32 needs bits32 */
static inline float leg_fabs32(float x) {
    return leg_from_bits32(leg_bits32(x) & 0x7fffffffU);
}
/*@ end */

/*@ mul_add64 */
/* a b + c as leg-math's mul_add64 computes it: one rounding where the compiler targets FMA on
 * x86-64 (__FMA__: -mfma, or -march=native on any x86-64 since 2013) or on AArch64, as rustc
 * with the `fma` target feature does; else a * b + c. (Elsewhere, compile with
 * -ffp-contract=off for the Rust kernels' bits: GCC fuses a * b + c by default where the
 * target can.) */
LEG_ALWAYS_INLINE double leg_mul_add64(double a, double b, double c) {
#if (defined(__GNUC__) || defined(__clang__)) && (defined(__FMA__) || defined(__aarch64__))
    return __builtin_fma(a, b, c);
#else
    return a * b + c;
#endif
}
/*@ end */

/*@ mul_add32 */
/* leg_mul_add64 in single precision. */
LEG_ALWAYS_INLINE float leg_mul_add32(float a, float b, float c) {
#if (defined(__GNUC__) || defined(__clang__)) && (defined(__FMA__) || defined(__aarch64__))
    return __builtin_fmaf(a, b, c);
#else
    return a * b + c;
#endif
}
/*@ end */

/*@ sqrt64 needs bits64 */
/* √x for f64, correctly rounded. */
static inline double leg_sqrt64(double x) {
#if !defined(LEG_SOFT_MATH) && (defined(__GNUC__) || defined(__clang__)) && defined(__x86_64__)
    double r;
    __asm__("sqrtsd %1, %0" : "=x"(r) : "x"(x));
    return r;
#else
    uint64_t ix = leg_bits64(x);
    uint64_t m, q, rem, trial;
    int e, i;
    if ((ix & 0x7ff0000000000000ULL) == 0x7ff0000000000000ULL) {
        return x * x + x; /* sqrt(NaN) = NaN, sqrt(+inf) = +inf, sqrt(-inf) = NaN */
    }
    if ((ix << 1) == 0) {
        return x; /* ±0 */
    }
    if (ix >> 63) {
        return (x - x) / (x - x); /* negative */
    }
    /* x = m 2^e with 2^52 <= m < 2^53 */
    e = (int)(ix >> 52);
    m = ix & 0x000fffffffffffffULL;
    if (e == 0) {
        e = -1074;
        while (m < 0x0010000000000000ULL) {
            m <<= 1;
            e -= 1;
        }
    } else {
        m |= 0x0010000000000000ULL;
        e -= 1075;
    }
    /* An even exponent: 2^52 <= m < 2^54, and √x = √m 2^(e/2) with 2^26 <= √m < 2^27. */
    if (e & 1) {
        m <<= 1;
        e -= 1;
    }
    /* q = floor(√(m 4^27)), 54 bits: the 53 of the result and one more, two bits of m 4^27 at a
     * time from the top; the remainder stays below 2q + 1 < 2^56. */
    q = 0;
    rem = 0;
    for (i = 53; i >= 0; i--) {
        int at = 2 * i - 54;
        uint64_t two = at >= 0 ? (m >> at) & 3 : 0;
        rem = (rem << 2) | two;
        trial = (q << 2) | 1;
        if (rem >= trial) {
            rem -= trial;
            q = (q << 1) | 1;
        } else {
            q <<= 1;
        }
    }
    /* No square root lies halfway between two doubles: the extra bit alone decides. √x =
     * (q / 2) 2^(e/2 - 26), and (q + 1) / 2 is the significand, carrying into the exponent. */
    q = (q + 1) >> 1;
    return leg_from_bits64(((uint64_t)(e / 2 + 26 + 1023) << 52) + (q - 0x0010000000000000ULL));
#endif
}
/*@ end */

/*@ sqrt32 needs bits32 */
/* √x for f32, correctly rounded (VSQRT on a Cortex-M4F). */
LEG_ALWAYS_INLINE float leg_sqrt32(float x) {
#if !defined(LEG_SOFT_MATH) && (defined(__GNUC__) || defined(__clang__)) && defined(__x86_64__)
    float r;
    __asm__("sqrtss %1, %0" : "=x"(r) : "x"(x));
    return r;
#elif !defined(LEG_SOFT_MATH) && (defined(__GNUC__) || defined(__clang__)) && defined(__arm__) && defined(__ARM_FP) && (__ARM_FP & 4)
    float r;
    __asm__("vsqrt.f32 %0, %1" : "=t"(r) : "t"(x));
    return r;
#else
    uint32_t ix = leg_bits32(x);
    uint32_t m, q, rem, trial;
    int e, i;
    if ((ix & 0x7f800000U) == 0x7f800000U) {
        return x * x + x;
    }
    if ((ix << 1) == 0) {
        return x;
    }
    if (ix >> 31) {
        return (x - x) / (x - x);
    }
    /* x = m 2^e with 2^24 <= m < 2^25 */
    e = (int)(ix >> 23);
    m = ix & 0x007fffffU;
    if (e == 0) {
        e = -149;
        while (m < 0x00800000U) {
            m <<= 1;
            e -= 1;
        }
    } else {
        m |= 0x00800000U;
        e -= 150;
    }
    m <<= 1;
    e -= 1;
    /* An even exponent: 2^24 <= m < 2^26, 2^12 <= √m < 2^13. */
    if (e & 1) {
        m <<= 1;
        e -= 1;
    }
    /* q = floor(√(m 4^12)), 25 bits. */
    q = 0;
    rem = 0;
    for (i = 24; i >= 0; i--) {
        int at = 2 * i - 24;
        uint32_t two = at >= 0 ? (m >> at) & 3 : 0;
        rem = (rem << 2) | two;
        trial = (q << 2) | 1;
        if (rem >= trial) {
            rem -= trial;
            q = (q << 1) | 1;
        } else {
            q <<= 1;
        }
    }
    /* √x = (q / 2) 2^(e/2 - 11). */
    q = (q + 1) >> 1;
    return leg_from_bits32(((uint32_t)(e / 2 - 11 + 23 + 127) << 23) + (q - 0x00800000U));
#endif
}
/*@ end */

/*@ scalbn64 needs bits64 */
/* x 2^n (musl's scalbn). */
static inline double leg_scalbn64(double x, int n) {
    double y = x;
    if (n > 1023) {
        y *= 0x1p1023;
        n -= 1023;
        if (n > 1023) {
            y *= 0x1p1023;
            n -= 1023;
            if (n > 1023) {
                n = 1023;
            }
        }
    } else if (n < -1022) {
        /* The factor 0x1p-1022 * 0x1p53 makes the rounding of subnormals single. */
        y *= 0x1p-1022 * 0x1p53;
        n += 1022 - 53;
        if (n < -1022) {
            y *= 0x1p-1022 * 0x1p53;
            n += 1022 - 53;
            if (n < -1022) {
                n = -1022;
            }
        }
    }
    return y * leg_from_bits64((uint64_t)(0x3ff + n) << 52);
}
/*@ end */

/*@ floor64 needs bits64 */
/* The largest integer not above x (exact). */
static inline double leg_floor64(double x) {
    uint64_t u = leg_bits64(x);
    int e = (int)((u >> 52) & 0x7ff) - 0x3ff;
    uint64_t m;
    if (e >= 52) {
        return x;
    }
    if (e < 0) {
        if ((u << 1) == 0) {
            return x;
        }
        return (u >> 63) ? -1.0 : 0.0;
    }
    m = 0x000fffffffffffffULL >> e;
    if ((u & m) == 0) {
        return x;
    }
    if (u >> 63) {
        u += m;
    }
    return leg_from_bits64(u & ~m);
}
/*@ end */

/*@ rem_pio2_large needs scalbn64 floor64 */
/* x − n π/2 for large x, n mod 8 (fdlibm's __kernel_rem_pio2, as musl has it for doubles);
 * x is given as nx 24-bit pieces tx, e0 the exponent of the first; prec 0 or 1. */
static const int leg_ipio2[66] = {
    0xA2F983, 0x6E4E44, 0x1529FC, 0x2757D1, 0xF534DD, 0xC0DB62, 0x95993C, 0x439041, 0xFE5163,
    0xABDEBB, 0xC561B7, 0x246E3A, 0x424DD2, 0xE00649, 0x2EEA09, 0xD1921C, 0xFE1DEB, 0x1CB129,
    0xA73EE8, 0x8235F5, 0x2EBB44, 0x84E99C, 0x7026B4, 0x5F7E41, 0x3991D6, 0x398353, 0x39F49C,
    0x845F8B, 0xBDF928, 0x3B1FF8, 0x97FFDE, 0x05980F, 0xEF2F11, 0x8B5A0A, 0x6D1F6D, 0x367ECF,
    0x27CB09, 0xB74F46, 0x3F669E, 0x5FEA2D, 0x7527BA, 0xC7EBE5, 0xF17B3D, 0x0739F7, 0x8A5292,
    0xEA6BFB, 0x5FB11F, 0x8D5D08, 0x560330, 0x46FC7B, 0x6BABF0, 0xCFBC20, 0x9AF436, 0x1DA9E3,
    0x91615E, 0xE61B08, 0x659985, 0x5F14A0, 0x68408D, 0xFFD880, 0x4D7327, 0x310606, 0x1556CA,
    0x73A8C9, 0x60E27B, 0xC08C6B,
};

static const double leg_pio2_parts[8] = {
    1.57079625129699707031e+00, /* 0x3FF921FB, 0x40000000 */
    7.54978941586159635335e-08, /* 0x3E74442D, 0x00000000 */
    5.39030252995776476554e-15, /* 0x3CF84698, 0x80000000 */
    3.28200341580791294123e-22, /* 0x3B78CC51, 0x60000000 */
    1.27065575308067607349e-29, /* 0x39F01B83, 0x80000000 */
    1.22933308981111328932e-36, /* 0x387A2520, 0x40000000 */
    2.73370053816464559624e-44, /* 0x36E38222, 0x80000000 */
    2.16741683877804819444e-51, /* 0x3569F31D, 0x00000000 */
};

static inline int leg_rem_pio2_large(const double *x, double *y, int e0, int nx, int prec) {
    static const int init_jk[2] = {3, 4};
    int jz, jx, jv, jp, jk, carry, n, iq[20], i, j, k, m, q0, ih;
    double z, fw, f[20], fq[20], q[20];

    jk = init_jk[prec];
    jp = jk;
    jx = nx - 1;
    jv = (e0 - 3) / 24;
    if (jv < 0) {
        jv = 0;
    }
    q0 = e0 - 24 * (jv + 1);
    j = jv - jx;
    m = jx + jk;
    for (i = 0; i <= m; i++, j++) {
        f[i] = j < 0 ? 0.0 : (double)leg_ipio2[j];
    }
    for (i = 0; i <= jk; i++) {
        for (j = 0, fw = 0.0; j <= jx; j++) {
            fw += x[j] * f[jx + i - j];
        }
        q[i] = fw;
    }
    jz = jk;
recompute:
    for (i = 0, j = jz, z = q[jz]; j > 0; i++, j--) {
        fw = (double)(int)(0x1p-24 * z);
        iq[i] = (int)(z - 0x1p24 * fw);
        z = q[j - 1] + fw;
    }
    z = leg_scalbn64(z, q0);
    z -= 8.0 * leg_floor64(z * 0.125);
    n = (int)z;
    z -= (double)n;
    ih = 0;
    if (q0 > 0) {
        i = iq[jz - 1] >> (24 - q0);
        n += i;
        iq[jz - 1] -= i << (24 - q0);
        ih = iq[jz - 1] >> (23 - q0);
    } else if (q0 == 0) {
        ih = iq[jz - 1] >> 23;
    } else if (z >= 0.5) {
        ih = 2;
    }
    if (ih > 0) {
        n += 1;
        carry = 0;
        for (i = 0; i < jz; i++) {
            j = iq[i];
            if (carry == 0) {
                if (j != 0) {
                    carry = 1;
                    iq[i] = 0x1000000 - j;
                }
            } else {
                iq[i] = 0xffffff - j;
            }
        }
        if (q0 > 0) {
            switch (q0) {
            case 1:
                iq[jz - 1] &= 0x7fffff;
                break;
            case 2:
                iq[jz - 1] &= 0x3fffff;
                break;
            }
        }
        if (ih == 2) {
            z = 1.0 - z;
            if (carry != 0) {
                z -= leg_scalbn64(1.0, q0);
            }
        }
    }
    if (z == 0.0) {
        j = 0;
        for (i = jz - 1; i >= jk; i--) {
            j |= iq[i];
        }
        if (j == 0) {
            for (k = 1; iq[jk - k] == 0; k++) {
            }
            for (i = jz + 1; i <= jz + k; i++) {
                f[jx + i] = (double)leg_ipio2[jv + i];
                for (j = 0, fw = 0.0; j <= jx; j++) {
                    fw += x[j] * f[jx + i - j];
                }
                q[i] = fw;
            }
            jz += k;
            goto recompute;
        }
    }
    if (z == 0.0) {
        jz -= 1;
        q0 -= 24;
        while (iq[jz] == 0) {
            jz--;
            q0 -= 24;
        }
    } else {
        z = leg_scalbn64(z, -q0);
        if (z >= 0x1p24) {
            fw = (double)(int)(0x1p-24 * z);
            iq[jz] = (int)(z - 0x1p24 * fw);
            jz += 1;
            q0 += 24;
            iq[jz] = (int)fw;
        } else {
            iq[jz] = (int)z;
        }
    }
    fw = leg_scalbn64(1.0, q0);
    for (i = jz; i >= 0; i--) {
        q[i] = fw * (double)iq[i];
        fw *= 0x1p-24;
    }
    /* The loop below writes fq[0] (jz >= 0 here), which gcc cannot see. */
    fq[0] = 0.0;
    for (i = jz; i >= 0; i--) {
        for (fw = 0.0, k = 0; k <= jp && k <= jz - i; k++) {
            fw += leg_pio2_parts[k] * q[i + k];
        }
        fq[jz - i] = fw;
    }
    fw = 0.0;
    for (i = jz; i >= 0; i--) {
        fw += fq[i];
    }
    y[0] = ih == 0 ? fw : -fw;
    if (prec == 1) {
        fw = fq[0] - fw;
        for (i = 1; i <= jz; i++) {
            fw += fq[i];
        }
        y[1] = ih == 0 ? fw : -fw;
    }
    return n & 7;
}
/*@ end */

/*@ rem_pio2 needs bits64 rem_pio2_large */
/* x − n π/2 as y[0] + y[1], and n (musl's __rem_pio2). */
static inline double leg_rem_pio2_medium(double x, uint32_t ix, double *y, int *n) {
    static const double toint = 1.5 / 2.220446049250313080847e-16;
    static const double invpio2 = 6.36619772367581382433e-01;
    static const double pio2_1 = 1.57079632673412561417e+00;
    static const double pio2_1t = 6.07710050650619224932e-11;
    static const double pio2_2 = 6.07710050630396597660e-11;
    static const double pio2_2t = 2.02226624879595063154e-21;
    static const double pio2_3 = 2.02226624871116645580e-21;
    static const double pio2_3t = 8.47842766036889956997e-32;
    double fn, r, w, t;
    int ey, ex;
    fn = (x * invpio2 + toint) - toint;
    *n = (int)fn;
    r = x - fn * pio2_1;
    w = fn * pio2_1t;
    y[0] = r - w;
    ey = (int)(leg_bits64(y[0]) >> 52) & 0x7ff;
    ex = (int)(ix >> 20);
    if (ex - ey > 16) {
        t = r;
        w = fn * pio2_2;
        r = t - w;
        w = fn * pio2_2t - ((t - r) - w);
        y[0] = r - w;
        ey = (int)(leg_bits64(y[0]) >> 52) & 0x7ff;
        if (ex - ey > 49) {
            t = r;
            w = fn * pio2_3;
            r = t - w;
            w = fn * pio2_3t - ((t - r) - w);
            y[0] = r - w;
        }
    }
    y[1] = (r - y[0]) - w;
    return y[0];
}

static inline int leg_rem_pio2(double x, double *y) {
    static const double pio2_1 = 1.57079632673412561417e+00;
    static const double pio2_1t = 6.07710050650619224932e-11;
    uint64_t u = leg_bits64(x);
    double z, tx[3], ty[2];
    int sign = (int)(u >> 63), n, i;
    uint32_t ix = (uint32_t)(u >> 32) & 0x7fffffff;
    if (ix <= 0x400f6a7a) {
        if ((ix & 0xfffff) == 0x921fb) {
            leg_rem_pio2_medium(x, ix, y, &n);
            return n;
        }
        if (ix <= 0x4002d97c) {
            if (!sign) {
                z = x - pio2_1;
                y[0] = z - pio2_1t;
                y[1] = (z - y[0]) - pio2_1t;
                return 1;
            }
            z = x + pio2_1;
            y[0] = z + pio2_1t;
            y[1] = (z - y[0]) + pio2_1t;
            return -1;
        }
        if (!sign) {
            z = x - 2 * pio2_1;
            y[0] = z - 2 * pio2_1t;
            y[1] = (z - y[0]) - 2 * pio2_1t;
            return 2;
        }
        z = x + 2 * pio2_1;
        y[0] = z + 2 * pio2_1t;
        y[1] = (z - y[0]) + 2 * pio2_1t;
        return -2;
    }
    if (ix <= 0x401c463b) {
        if (ix <= 0x4015fdbc) {
            if (ix == 0x4012d97c) {
                leg_rem_pio2_medium(x, ix, y, &n);
                return n;
            }
            if (!sign) {
                z = x - 3 * pio2_1;
                y[0] = z - 3 * pio2_1t;
                y[1] = (z - y[0]) - 3 * pio2_1t;
                return 3;
            }
            z = x + 3 * pio2_1;
            y[0] = z + 3 * pio2_1t;
            y[1] = (z - y[0]) + 3 * pio2_1t;
            return -3;
        }
        if (ix == 0x401921fb) {
            leg_rem_pio2_medium(x, ix, y, &n);
            return n;
        }
        if (!sign) {
            z = x - 4 * pio2_1;
            y[0] = z - 4 * pio2_1t;
            y[1] = (z - y[0]) - 4 * pio2_1t;
            return 4;
        }
        z = x + 4 * pio2_1;
        y[0] = z + 4 * pio2_1t;
        y[1] = (z - y[0]) + 4 * pio2_1t;
        return -4;
    }
    if (ix < 0x413921fb) {
        leg_rem_pio2_medium(x, ix, y, &n);
        return n;
    }
    if (ix >= 0x7ff00000) {
        y[0] = y[1] = x - x;
        return 0;
    }
    /* z = scalbn(|x|, -ilogb(x) + 23), cut into 24-bit pieces */
    u &= (uint64_t)-1 >> 12;
    u |= (uint64_t)(0x3ff + 23) << 52;
    z = leg_from_bits64(u);
    for (i = 0; i < 2; i++) {
        tx[i] = (double)(int32_t)z;
        z = (z - tx[i]) * 0x1p24;
    }
    tx[i] = z;
    while (tx[i] == 0.0) {
        i--;
    }
    n = leg_rem_pio2_large(tx, ty, (int)(ix >> 20) - (0x3ff + 23), i + 1, 1);
    if (sign) {
        y[0] = -ty[0];
        y[1] = -ty[1];
        return -n;
    }
    y[0] = ty[0];
    y[1] = ty[1];
    return n;
}
/*@ end */

/*@ k_sin64 */
/* sin on [−π/4, π/4] of x + y (fdlibm's __kernel_sin). */
static inline double leg_k_sin64(double x, double y, int iy) {
    static const double S1 = -1.66666666666666324348e-01, S2 = 8.33333333332248946124e-03,
                        S3 = -1.98412698298579493134e-04, S4 = 2.75573137070700676789e-06,
                        S5 = -2.50507602534068634195e-08, S6 = 1.58969099521155010221e-10;
    double z = x * x, w = z * z, r, v;
    r = S2 + z * (S3 + z * S4) + z * w * (S5 + z * S6);
    v = z * x;
    if (iy == 0) {
        return x + v * (S1 + z * r);
    }
    return x - ((z * (0.5 * y - v * r) - y) - v * S1);
}
/*@ end */

/*@ k_cos64 */
/* cos on [−π/4, π/4] of x + y (fdlibm's __kernel_cos). */
static inline double leg_k_cos64(double x, double y) {
    static const double C1 = 4.16666666666666019037e-02, C2 = -1.38888888888741095749e-03,
                        C3 = 2.48015872894767294178e-05, C4 = -2.75573143513906633035e-07,
                        C5 = 2.08757232129817482790e-09, C6 = -1.13596475577881948265e-11;
    double hz, z, r, w;
    z = x * x;
    w = z * z;
    r = z * (C1 + z * (C2 + z * C3)) + w * w * (C4 + z * (C5 + z * C6));
    hz = 0.5 * z;
    w = 1.0 - hz;
    return w + (((1.0 - w) - hz) + (z * r - x * y));
}
/*@ end */

/*@ sincos64_libm needs bits64 rem_pio2 k_sin64 k_cos64 */
/* musl's sincos for |x| > 1e5, NaN and ±∞ (leg-math's sincos64 hands those over). */
LEG_COLD void leg_sincos64_libm(double x, double *sin, double *cos) {
    double y[2], s, c;
    uint32_t ix = (uint32_t)(leg_bits64(x) >> 32) & 0x7fffffff;
    int n;
    if (ix <= 0x3fe921fb) {
        if (ix < 0x3e46a09e) {
            *sin = x;
            *cos = 1.0;
            return;
        }
        *sin = leg_k_sin64(x, 0.0, 0);
        *cos = leg_k_cos64(x, 0.0);
        return;
    }
    if (ix >= 0x7ff00000) {
        *sin = *cos = x - x;
        return;
    }
    n = leg_rem_pio2(x, y);
    s = leg_k_sin64(y[0], y[1], 1);
    c = leg_k_cos64(y[0], y[1]);
    switch (n & 3) {
    case 0:
        *sin = s;
        *cos = c;
        break;
    case 1:
        *sin = c;
        *cos = -s;
        break;
    case 2:
        *sin = -s;
        *cos = -c;
        break;
    default:
        *sin = -c;
        *cos = s;
        break;
    }
}
/*@ end */

/*@ sincos64 needs bits64 fabs64 mul_add64 sincos64_libm */
/* Sine and cosine in double precision (leg-math's sincos64): for |x| <= 1e5 one round of
 * fdlibm's medium reduction (two more where it cancelled more than 16 bits) and fdlibm's
 * polynomials on the remainder, ≤ 2 ulp; musl's sincos beyond. */
LEG_COLD double leg_near_a_multiple_of_half_pi(double x, double k) {
    static const double P1 = 1.57079632673412561417e+00, P2 = 6.07710050630396597660e-11,
                        P2T = 2.02226624879595063154e-21, P3 = 2.02226624871116645580e-21,
                        P3T = 8.47842766036889956997e-32;
    double t = x - k * P1, w = k * P2, r = t - w, y0;
    w = k * P2T - ((t - r) - w);
    y0 = r - w;
    if ((int)((leg_bits64(x) >> 52) & 0x7ff) - (int)((leg_bits64(y0) >> 52) & 0x7ff) <= 49) {
        return y0;
    }
    t = r;
    w = k * P3;
    r = t - w;
    w = k * P3T - ((t - r) - w);
    return r - w;
}

LEG_ALWAYS_INLINE void leg_sincos64(double x, double *sin, double *cos) {
    static const double INV_PIO2 = 6.36619772367581382433e-01, TO_INT = 6755399441055744.0,
                        P1 = 1.57079632673412561417e+00, P1T = 6.07710050650619224932e-11;
    static const double S1 = -1.66666666666666324348e-01, S2 = 8.33333333332248946124e-03,
                        S3 = -1.98412698298579493134e-04, S4 = 2.75573137070700676789e-06,
                        S5 = -2.50507602534068634195e-08, S6 = 1.58969099521155010221e-10;
    static const double C1 = 4.16666666666666019037e-02, C2 = -1.38888888888741095749e-03,
                        C3 = 2.48015872894767294178e-05, C4 = -2.75573143513906633035e-07,
                        C5 = 2.08757232129817482790e-09, C6 = -1.13596475577881948265e-11;
    double k, y, z, z2, z4, p, q, s, c;
    if (!(leg_fabs64(x) <= 1e5)) {
        leg_sincos64_libm(x, sin, cos);
        return;
    }
    k = leg_mul_add64(x, INV_PIO2, TO_INT) - TO_INT;
    y = leg_mul_add64(-k, P1T, leg_mul_add64(-k, P1, x));
    if (!(leg_fabs64(y) >= leg_fabs64(x) * (1.0 / 65536.0))) {
        y = leg_near_a_multiple_of_half_pi(x, k);
    }
    /* the polynomials by Estrin's scheme, each step a multiply-add as leg-math's poly64 */
    z = y * y;
    z2 = z * z;
    z4 = z2 * z2;
    p = leg_mul_add64(z4, leg_mul_add64(z, S6, S5),
                      leg_mul_add64(z2, leg_mul_add64(z, S4, S3), leg_mul_add64(z, S2, S1)));
    q = leg_mul_add64(z4, leg_mul_add64(z, C6, C5),
                      leg_mul_add64(z2, leg_mul_add64(z, C4, C3), leg_mul_add64(z, C2, C1)));
    s = leg_mul_add64(z * y, p, y);
    c = leg_mul_add64(z2, q, leg_mul_add64(-0.5, z, 1.0));
    switch (leg_bits64(k + TO_INT) & 3) {
    case 0:
        *sin = s;
        *cos = c;
        break;
    case 1:
        *sin = c;
        *cos = -s;
        break;
    case 2:
        *sin = -s;
        *cos = -c;
        break;
    default:
        *sin = -c;
        *cos = s;
        break;
    }
}
/*@ end */

/*@ sincos32 needs bits32 fabs32 */
/* Sine and cosine in single precision only (leg-math's sincos32): Cephes' sinf/cosf, reduction
 * by π/4 in three parts for |x| <= 8192, the exact remainder against 256 bits of 2/π beyond
 * (Payne–Hanek, in 32-bit integer pieces where leg-math uses u128). */
LEG_ALWAYS_INLINE void leg_poly32(float x, float r, uint32_t quadrant, float *sin, float *cos) {
    static const float SF1 = -1.9515296e-4f, SF2 = 8.332161e-3f, SF3 = 1.6666655e-1f;
    static const float CF1 = 2.4433157e-5f, CF2 = 1.3887316e-3f, CF3 = 4.1666646e-2f;
    float z = r * r, s, c, si, co;
    s = ((SF1 * z + SF2) * z - SF3) * z * r + r;
    c = ((CF1 * z - CF2) * z + CF3) * z * z - 0.5f * z + 1.0f;
    switch (quadrant & 3) {
    case 0:
        si = s;
        co = c;
        break;
    case 1:
        si = c;
        co = -s;
        break;
    case 2:
        si = -s;
        co = -c;
        break;
    default:
        si = -c;
        co = s;
        break;
    }
    *sin = x < 0.0f ? -si : si;
    *cos = co;
}

/* The 128-bit product a b of two 64-bit numbers, as hi 2^64 + lo. */
static inline void leg_mul64x64(uint64_t a, uint64_t b, uint64_t *hi, uint64_t *lo) {
    uint64_t a0 = a & 0xffffffffU, a1 = a >> 32, b0 = b & 0xffffffffU, b1 = b >> 32;
    uint64_t p00 = a0 * b0, p01 = a0 * b1, p10 = a1 * b0, p11 = a1 * b1;
    uint64_t mid = (p00 >> 32) + (p01 & 0xffffffffU) + (p10 & 0xffffffffU);
    *lo = (p00 & 0xffffffffU) | (mid << 32);
    *hi = p11 + (p01 >> 32) + (p10 >> 32) + (mid >> 32);
}

/* Bit i of hi 2^64 + lo. */
static inline int leg_bit128(uint64_t hi, uint64_t lo, int i) {
    return (int)((i >= 64 ? hi >> (i - 64) : lo >> i) & 1);
}

/* Whether any of bits 0..i-1 of hi 2^64 + lo is set. */
static inline int leg_any_below128(uint64_t hi, uint64_t lo, int i) {
    if (i <= 0) {
        return 0;
    }
    if (i < 64) {
        return (lo & ((1ULL << i) - 1)) != 0;
    }
    return lo != 0 || (i > 64 && (hi & ((1ULL << (i - 64)) - 1)) != 0);
}

/* hi 2^64 + lo rounded to the nearest f32, ties to even (Rust's `u128 as f32`). */
static inline float leg_u128_to_f32(uint64_t hi, uint64_t lo) {
    int top = 127, shift;
    uint64_t mant;
    uint32_t bits;
    if (hi == 0 && lo < 0x1000000U) {
        return (float)(uint32_t)lo; /* exact */
    }
    while (!leg_bit128(hi, lo, top)) {
        top--;
    }
    /* The 24 bits from `top` down, then the round bit and whether anything lies below it. */
    shift = top - 23;
    mant = (shift >= 64 ? hi >> (shift - 64) : (lo >> shift) | (hi << (64 - shift))) & 0xffffffU;
    bits = ((uint32_t)(top + 127) << 23) + (uint32_t)(mant - 0x800000U);
    if (leg_bit128(hi, lo, shift - 1) && (leg_any_below128(hi, lo, shift - 1) || (mant & 1))) {
        bits += 1;
    }
    return leg_from_bits32(bits);
}

static const uint32_t leg_two_over_pi[8] = {
    0xA2F9836EU, 0x4E441529U, 0xFC2757D1U, 0xF534DDC0U, 0xDB629599U, 0x3C439041U, 0xFE5163ABU, 0xDEBBC561U,
};

/* Bits at..at+31 of floor(2^256 2/π) (zero above bit 255). */
static inline uint64_t leg_window32(uint32_t at) {
    uint32_t i = at / 32;
    uint64_t w0 = i <= 7 ? leg_two_over_pi[7 - i] : 0;
    uint64_t w1 = i + 1 <= 7 ? leg_two_over_pi[7 - (i + 1)] : 0;
    return (((w1 << 32) | w0) >> (at % 32)) & 0xffffffffU;
}

LEG_COLD void leg_sincos32_large(float x, float *sin, float *cos) {
    static const uint64_t PIO2_FIXED = 0x6487ED5110B4611AULL;
    float ax = leg_fabs32(x), magnitude, r;
    uint32_t bits, quadrant, low;
    uint64_t m, lo, hi, a, b, mid, low64, high64, f_hi, f_lo, p_hi, p_lo;
    int k, negative = 0;
    if (!(ax <= 3.40282347e+38f)) {
        *sin = *cos = leg_from_bits32(0x7fc00000U); /* NaN for ±∞ and NaN, as f32::NAN */
        return;
    }
    bits = leg_bits32(ax);
    m = (bits & 0x7fffffU) | 0x800000U;
    k = (int)(bits >> 23) - 150;
    low = (uint32_t)(256 - 96 - k);
    lo = leg_window32(low) | (leg_window32(low + 32) << 32);
    hi = leg_window32(low + 64) | (leg_window32(low + 96) << 32);
    /* m (hi 2^64 + lo) mod 2^98: m lo in full, m hi mod 2^64 above it. */
    a = m * (lo & 0xffffffffU);
    b = m * (lo >> 32);
    mid = (a >> 32) + (b & 0xffffffffU);
    low64 = (a & 0xffffffffU) | (mid << 32);
    high64 = m * hi + (b >> 32) + (mid >> 32);
    quadrant = (uint32_t)(high64 >> 32) & 3;
    /* The 96 fraction bits: f_hi (32 bits) 2^64 + f_lo. */
    f_hi = high64 & 0xffffffffU;
    f_lo = low64;
    if (f_hi >= 0x80000000U) {
        /* Nearer the next quadrant: the fraction minus 1, negated. */
        f_lo = ~f_lo + 1;
        f_hi = (~f_hi + (f_lo == 0)) & 0xffffffffU;
        quadrant += 1;
        negative = 1;
    }
    /* |fraction| 2^-96 quadrants in radians: its top 64 bits times π/2 2^62, one rounding to
     * f32, then an exact scaling by 2^-126. */
    leg_mul64x64((f_hi << 32) | (f_lo >> 32), PIO2_FIXED, &p_hi, &p_lo);
    magnitude = leg_u128_to_f32(p_hi, p_lo) * leg_from_bits32(0x00800000U);
    r = negative ? -magnitude : magnitude;
    leg_poly32(x, r, quadrant, sin, cos);
}

static inline void leg_sincos32(float x, float *sin, float *cos) {
    static const float FOUR_OVER_PI = 1.2732395f, DP1 = 0.78515625f, DP2 = 2.4187565e-4f,
                       DP3 = 3.774895e-8f;
    float ax = leg_fabs32(x), y;
    uint32_t j;
    if (!(ax <= 8192.0f)) {
        leg_sincos32_large(x, sin, cos);
        return;
    }
    j = (uint32_t)(ax * FOUR_OVER_PI);
    j += j & 1;
    y = (float)j;
    leg_poly32(x, ((ax - y * DP1) - y * DP2) - y * DP3, j >> 1, sin, cos);
}
/*@ end */

/*@ tan64 needs bits64 rem_pio2 */
/* tan in double precision (musl's tan and __tan). */
static inline double leg_k_tan64(double x, double y, int odd) {
    static const double T[13] = {
        3.33333333333334091986e-01, 1.33333333333201242699e-01, 5.39682539762260521377e-02,
        2.18694882948595424599e-02, 8.86323982359930005737e-03, 3.59207910759131235356e-03,
        1.45620945432529025516e-03, 5.88041240820264096874e-04, 2.46463134818469906812e-04,
        7.81794442939557092300e-05, 7.14072491382608190305e-05, -1.85586374855275456654e-05,
        2.59073051863633712884e-05,
    };
    static const double pio4 = 7.85398163397448278999e-01, pio4lo = 3.06161699786838301793e-17;
    double z, r, v, w, s, a, w0, a0;
    uint32_t hx = (uint32_t)(leg_bits64(x) >> 32);
    int big = (hx & 0x7fffffff) >= 0x3FE59428, sign = (int)(hx >> 31);
    if (big) {
        if (sign) {
            x = -x;
            y = -y;
        }
        x = (pio4 - x) + (pio4lo - y);
        y = 0.0;
    }
    z = x * x;
    w = z * z;
    r = T[1] + w * (T[3] + w * (T[5] + w * (T[7] + w * (T[9] + w * T[11]))));
    v = z * (T[2] + w * (T[4] + w * (T[6] + w * (T[8] + w * (T[10] + w * T[12])))));
    s = z * x;
    r = y + z * (s * (r + v) + y) + s * T[0];
    w = x + r;
    if (big) {
        s = 1.0 - 2.0 * (double)odd;
        v = s - 2.0 * (x + (r - w * w / (w + s)));
        return sign ? -v : v;
    }
    if (!odd) {
        return w;
    }
    w0 = leg_from_bits64(leg_bits64(w) & 0xffffffff00000000ULL);
    v = r - (w0 - x);
    a = -1.0 / w;
    a0 = leg_from_bits64(leg_bits64(a) & 0xffffffff00000000ULL);
    return a0 + a * (1.0 + a0 * w0 + a0 * v);
}

static inline double leg_tan64(double x) {
    double y[2];
    uint32_t ix = (uint32_t)(leg_bits64(x) >> 32) & 0x7fffffff;
    int n;
    if (ix <= 0x3fe921fb) {
        if (ix < 0x3e400000) {
            return x;
        }
        return leg_k_tan64(x, 0.0, 0);
    }
    if (ix >= 0x7ff00000) {
        return x - x;
    }
    n = leg_rem_pio2(x, y);
    return leg_k_tan64(y[0], y[1], n & 1);
}
/*@ end */

/*@ tan32 needs bits32 rem_pio2_large */
/* tan in single precision (musl's tanf, __tandf and __rem_pio2f: evaluated in double). */
static inline float leg_k_tan32(double x, int odd) {
    static const double T[6] = {
        0.333331395030791399758, 0.133392002712976742718, 0.0533812378445670393523,
        0.0245283181166547278873, 0.00297435743359967304927, 0.00946564784943673166728,
    };
    double z = x * x, r, s, t, u, w;
    r = T[4] + z * T[5];
    t = T[2] + z * T[3];
    w = z * z;
    s = z * x;
    u = T[0] + z * T[1];
    r = (x + s * u) + (s * w) * (t + w * r);
    return (float)(odd ? -1.0 / r : r);
}

static inline int leg_rem_pio2_32(float x, double *y) {
    static const double toint = 1.5 / 2.220446049250313080847e-16;
    static const double invpio2 = 6.36619772367581382433e-01;
    static const double pio2_1 = 1.57079631090164184570e+00, pio2_1t = 1.58932547735281966916e-08;
    double x64 = (double)x, tx[1], ty[1], fn;
    uint32_t ix = leg_bits32(x) & 0x7fffffff;
    int e0, n;
    if (ix < 0x4dc90fdb) {
        fn = (x64 * invpio2 + toint) - toint;
        *y = x64 - fn * pio2_1 - fn * pio2_1t;
        return (int)fn;
    }
    if (ix >= 0x7f800000) {
        *y = x64 - x64;
        return 0;
    }
    e0 = (int)(ix >> 23) - (0x7f + 23);
    tx[0] = (double)leg_from_bits32(ix - ((uint32_t)e0 << 23));
    n = leg_rem_pio2_large(tx, ty, e0, 1, 0);
    if (leg_bits32(x) >> 31) {
        *y = -ty[0];
        return -n;
    }
    *y = ty[0];
    return n;
}

static inline float leg_tan32(float x) {
    static const double t1pio2 = 1 * 1.57079632679489661923, t2pio2 = 2 * 1.57079632679489661923,
                        t3pio2 = 3 * 1.57079632679489661923, t4pio2 = 4 * 1.57079632679489661923;
    double x64 = (double)x, y;
    uint32_t ix = leg_bits32(x);
    int sign = (int)(ix >> 31), n;
    ix &= 0x7fffffff;
    if (ix <= 0x3f490fda) {
        if (ix < 0x39800000) {
            return x;
        }
        return leg_k_tan32(x64, 0);
    }
    if (ix <= 0x407b53d1) {
        if (ix <= 0x4016cbe3) {
            return leg_k_tan32(sign ? x64 + t1pio2 : x64 - t1pio2, 1);
        }
        return leg_k_tan32(sign ? x64 + t2pio2 : x64 - t2pio2, 0);
    }
    if (ix <= 0x40e231d5) {
        if (ix <= 0x40afeddf) {
            return leg_k_tan32(sign ? x64 + t3pio2 : x64 - t3pio2, 1);
        }
        return leg_k_tan32(sign ? x64 + t4pio2 : x64 - t4pio2, 0);
    }
    if (ix >= 0x7f800000) {
        return x - x;
    }
    n = leg_rem_pio2_32(x, &y);
    return leg_k_tan32(y, n & 1);
}
/*@ end */

/*@ asin_r64 */
/* The rational approximation of asin and acos (musl's R). */
static inline double leg_asin_r64(double z) {
    static const double pS0 = 1.66666666666666657415e-01, pS1 = -3.25565818622400915405e-01,
                        pS2 = 2.01212532134862925881e-01, pS3 = -4.00555345006794114027e-02,
                        pS4 = 7.91534994289814532176e-04, pS5 = 3.47933107596021167570e-05,
                        qS1 = -2.40339491173441421878e+00, qS2 = 2.02094576023350569471e+00,
                        qS3 = -6.88283971605453293030e-01, qS4 = 7.70381505559019352791e-02;
    double p = z * (pS0 + z * (pS1 + z * (pS2 + z * (pS3 + z * (pS4 + z * pS5)))));
    double q = 1.0 + z * (qS1 + z * (qS2 + z * (qS3 + z * qS4)));
    return p / q;
}
/*@ end */

/*@ asin64 needs bits64 fabs64 sqrt64 asin_r64 */
/* asin in double precision (musl's asin). */
static inline double leg_asin64(double x) {
    static const double pio2_hi = 1.57079632679489655800e+00, pio2_lo = 6.12323399573676603587e-17;
    double z, r, s, f, c;
    uint64_t u = leg_bits64(x);
    uint32_t hx = (uint32_t)(u >> 32), ix = hx & 0x7fffffff;
    if (ix >= 0x3ff00000) {
        if (((ix - 0x3ff00000) | (uint32_t)u) == 0) {
            return x * pio2_hi + 0x1p-120;
        }
        return 0.0 / (x - x);
    }
    if (ix < 0x3fe00000) {
        if (ix < 0x3e500000 && ix >= 0x00100000) {
            return x;
        }
        return x + x * leg_asin_r64(x * x);
    }
    z = (1.0 - leg_fabs64(x)) * 0.5;
    s = leg_sqrt64(z);
    r = leg_asin_r64(z);
    if (ix >= 0x3fef3333) {
        x = pio2_hi - (2.0 * (s + s * r) - pio2_lo);
    } else {
        f = leg_from_bits64(leg_bits64(s) & 0xffffffff00000000ULL);
        c = (z - f * f) / (s + f);
        x = 0.5 * pio2_hi - (2.0 * s * r - (pio2_lo - 2.0 * c) - (0.5 * pio2_hi - 2.0 * f));
    }
    return (hx >> 31) ? -x : x;
}
/*@ end */

/*@ acos64 needs bits64 sqrt64 asin_r64 */
/* acos in double precision (musl's acos). */
static inline double leg_acos64(double x) {
    static const double pio2_hi = 1.57079632679489655800e+00, pio2_lo = 6.12323399573676603587e-17;
    double z, w, s, c, df;
    uint64_t u = leg_bits64(x);
    uint32_t hx = (uint32_t)(u >> 32), ix = hx & 0x7fffffff;
    if (ix >= 0x3ff00000) {
        if (((ix - 0x3ff00000) | (uint32_t)u) == 0) {
            if (hx >> 31) {
                return 2 * pio2_hi + 0x1p-120;
            }
            return 0.0;
        }
        return 0.0 / (x - x);
    }
    if (ix < 0x3fe00000) {
        if (ix <= 0x3c600000) {
            return pio2_hi + 0x1p-120;
        }
        return pio2_hi - (x - (pio2_lo - x * leg_asin_r64(x * x)));
    }
    if (hx >> 31) {
        z = (1.0 + x) * 0.5;
        s = leg_sqrt64(z);
        w = leg_asin_r64(z) * s - pio2_lo;
        return 2 * (pio2_hi - (s + w));
    }
    z = (1.0 - x) * 0.5;
    s = leg_sqrt64(z);
    df = leg_from_bits64(leg_bits64(s) & 0xffffffff00000000ULL);
    c = (z - df * df) / (s + df);
    w = leg_asin_r64(z) * s + c;
    return 2 * (df + w);
}
/*@ end */

/*@ asin_r32 */
static inline float leg_asin_r32(float z) {
    static const float pS0 = 1.6666586697e-01f, pS1 = -4.2743422091e-02f, pS2 = -8.6563630030e-03f,
                       qS1 = -7.0662963390e-01f;
    float p = z * (pS0 + z * (pS1 + z * pS2));
    float q = 1.0f + z * qS1;
    return p / q;
}
/*@ end */

/*@ asin32 needs bits32 fabs32 sqrt64 asin_r32 */
/* asin in single precision (musl's asinf, whose square root is in double). */
static inline float leg_asin32(float x) {
    static const double pio2 = 1.570796326794896558e+00;
    double s;
    float z;
    uint32_t hx = leg_bits32(x), ix = hx & 0x7fffffff;
    if (ix >= 0x3f800000) {
        if (ix == 0x3f800000) {
            return (float)((double)x * pio2 + 0x1p-120);
        }
        return 0.0f / (x - x);
    }
    if (ix < 0x3f000000) {
        if (ix < 0x39800000 && ix >= 0x00800000) {
            return x;
        }
        return x + x * leg_asin_r32(x * x);
    }
    z = (1.0f - leg_fabs32(x)) * 0.5f;
    s = leg_sqrt64((double)z);
    x = (float)(pio2 - 2 * (s + s * (double)leg_asin_r32(z)));
    return (hx >> 31) ? -x : x;
}
/*@ end */

/*@ acos32 needs bits32 sqrt32 asin_r32 */
/* acos in single precision (musl's acosf). */
static inline float leg_acos32(float x) {
    static const float pio2_hi = 1.5707962513e+00f, pio2_lo = 7.5497894159e-08f;
    float z, w, s, c, df;
    uint32_t hx = leg_bits32(x), ix = hx & 0x7fffffff;
    if (ix >= 0x3f800000) {
        if (ix == 0x3f800000) {
            if (hx >> 31) {
                return 2 * pio2_hi + 0x1p-120f;
            }
            return 0.0f;
        }
        return 0.0f / (x - x);
    }
    if (ix < 0x3f000000) {
        if (ix <= 0x32800000) {
            return pio2_hi + 0x1p-120f;
        }
        return pio2_hi - (x - (pio2_lo - x * leg_asin_r32(x * x)));
    }
    if (hx >> 31) {
        z = (1 + x) * 0.5f;
        s = leg_sqrt32(z);
        w = leg_asin_r32(z) * s - pio2_lo;
        return 2 * (pio2_hi - (s + w));
    }
    z = (1 - x) * 0.5f;
    s = leg_sqrt32(z);
    df = leg_from_bits32(leg_bits32(s) & 0xfffff000U);
    c = (z - df * df) / (s + df);
    w = leg_asin_r32(z) * s + c;
    return 2 * (df + w);
}
/*@ end */

/*@ atan64 needs bits64 fabs64 */
/* atan in double precision (musl's atan). */
static inline double leg_atan64(double x) {
    static const double atanhi[4] = {
        4.63647609000806093515e-01, 7.85398163397448278999e-01, 9.82793723247329054082e-01,
        1.57079632679489655800e+00,
    };
    static const double atanlo[4] = {
        2.26987774529616870924e-17, 3.06161699786838301793e-17, 1.39033110312309984516e-17,
        6.12323399573676603587e-17,
    };
    static const double aT[11] = {
        3.33333333333329318027e-01, -1.99999999998764832476e-01, 1.42857142725034663711e-01,
        -1.11111104054623557880e-01, 9.09088713343650656196e-02, -7.69187620504482999495e-02,
        6.66107313738753120669e-02, -5.83357013379057348645e-02, 4.97687799461593236017e-02,
        -3.65315727442169155270e-02, 1.62858201153657823623e-02,
    };
    double w, s1, s2, z;
    uint32_t ix = (uint32_t)(leg_bits64(x) >> 32), sign = ix >> 31;
    int id;
    ix &= 0x7fffffff;
    if (ix >= 0x44100000) {
        if (x != x) {
            return x;
        }
        z = atanhi[3] + leg_from_bits64(0x03800000ULL);
        return sign ? -z : z;
    }
    if (ix < 0x3fdc0000) {
        if (ix < 0x3e400000) {
            return x;
        }
        id = -1;
    } else {
        x = leg_fabs64(x);
        if (ix < 0x3ff30000) {
            if (ix < 0x3fe60000) {
                id = 0;
                x = (2.0 * x - 1.0) / (2.0 + x);
            } else {
                id = 1;
                x = (x - 1.0) / (x + 1.0);
            }
        } else if (ix < 0x40038000) {
            id = 2;
            x = (x - 1.5) / (1.0 + 1.5 * x);
        } else {
            id = 3;
            x = -1.0 / x;
        }
    }
    z = x * x;
    w = z * z;
    s1 = z * (aT[0] + w * (aT[2] + w * (aT[4] + w * (aT[6] + w * (aT[8] + w * aT[10])))));
    s2 = w * (aT[1] + w * (aT[3] + w * (aT[5] + w * (aT[7] + w * aT[9]))));
    if (id < 0) {
        return x - x * (s1 + s2);
    }
    z = atanhi[id] - (x * (s1 + s2) - atanlo[id] - x);
    return sign ? -z : z;
}
/*@ end */

/*@ atan2_64 needs bits64 fabs64 atan64 */
/* atan2 in double precision (musl's atan2). */
static inline double leg_atan2_64(double y, double x) {
    static const double pi = 3.1415926535897931160E+00, pi_lo = 1.2246467991473531772E-16;
    double z;
    uint64_t ux = leg_bits64(x), uy = leg_bits64(y);
    uint32_t m, lx = (uint32_t)ux, ly = (uint32_t)uy, ix = (uint32_t)(ux >> 32),
                iy = (uint32_t)(uy >> 32);
    if (x != x || y != y) {
        return x + y;
    }
    if (((ix - 0x3ff00000) | lx) == 0) {
        return leg_atan64(y);
    }
    m = ((iy >> 31) & 1) | ((ix >> 30) & 2);
    ix &= 0x7fffffff;
    iy &= 0x7fffffff;
    if ((iy | ly) == 0) {
        switch (m) {
        case 0:
        case 1:
            return y;
        case 2:
            return pi;
        default:
            return -pi;
        }
    }
    if ((ix | lx) == 0) {
        return (m & 1) ? -pi / 2 : pi / 2;
    }
    if (ix == 0x7ff00000) {
        if (iy == 0x7ff00000) {
            switch (m) {
            case 0:
                return pi / 4;
            case 1:
                return -pi / 4;
            case 2:
                return 3 * pi / 4;
            default:
                return -3 * pi / 4;
            }
        }
        switch (m) {
        case 0:
            return 0.0;
        case 1:
            return -0.0;
        case 2:
            return pi;
        default:
            return -pi;
        }
    }
    if (ix + (64 << 20) < iy || iy == 0x7ff00000) {
        return (m & 1) ? -pi / 2 : pi / 2;
    }
    if ((m & 2) && iy + (64 << 20) < ix) {
        z = 0.0;
    } else {
        z = leg_atan64(leg_fabs64(y / x));
    }
    switch (m) {
    case 0:
        return z;
    case 1:
        return -z;
    case 2:
        return pi - (z - pi_lo);
    default:
        return (z - pi_lo) - pi;
    }
}
/*@ end */

/*@ atan32 needs bits32 fabs32 */
/* atan in single precision (musl's atanf). */
static inline float leg_atan32(float x) {
    static const float atanhi[4] = {4.6364760399e-01f, 7.8539812565e-01f, 9.8279368877e-01f, 1.5707962513e+00f};
    static const float atanlo[4] = {5.0121582440e-09f, 3.7748947079e-08f, 3.4473217170e-08f, 7.5497894159e-08f};
    static const float aT[5] = {3.3333328366e-01f, -1.9999158382e-01f, 1.4253635705e-01f, -1.0648017377e-01f,
                                6.1687607318e-02f};
    float w, s1, s2, z;
    uint32_t ix = leg_bits32(x), sign = ix >> 31;
    int id;
    ix &= 0x7fffffff;
    if (ix >= 0x4c800000) {
        if (x != x) {
            return x;
        }
        z = atanhi[3] + 0x1p-120f;
        return sign ? -z : z;
    }
    if (ix < 0x3ee00000) {
        if (ix < 0x39800000) {
            return x;
        }
        id = -1;
    } else {
        x = leg_fabs32(x);
        if (ix < 0x3f980000) {
            if (ix < 0x3f300000) {
                id = 0;
                x = (2.0f * x - 1.0f) / (2.0f + x);
            } else {
                id = 1;
                x = (x - 1.0f) / (x + 1.0f);
            }
        } else if (ix < 0x401c0000) {
            id = 2;
            x = (x - 1.5f) / (1.0f + 1.5f * x);
        } else {
            id = 3;
            x = -1.0f / x;
        }
    }
    z = x * x;
    w = z * z;
    s1 = z * (aT[0] + w * (aT[2] + w * aT[4]));
    s2 = w * (aT[1] + w * aT[3]);
    if (id < 0) {
        return x - x * (s1 + s2);
    }
    z = atanhi[id] - ((x * (s1 + s2) - atanlo[id]) - x);
    return sign ? -z : z;
}
/*@ end */

/*@ atan2_32 needs bits32 fabs32 atan32 */
/* atan2 in single precision (musl's atan2f). */
static inline float leg_atan2_32(float y, float x) {
    static const float pi = 3.1415927410e+00f, pi_lo = -8.7422776573e-08f;
    float z;
    uint32_t m, ix = leg_bits32(x), iy = leg_bits32(y);
    if (x != x || y != y) {
        return x + y;
    }
    if (ix == 0x3f800000) {
        return leg_atan32(y);
    }
    m = ((iy >> 31) & 1) | ((ix >> 30) & 2);
    ix &= 0x7fffffff;
    iy &= 0x7fffffff;
    if (iy == 0) {
        switch (m) {
        case 0:
        case 1:
            return y;
        case 2:
            return pi;
        default:
            return -pi;
        }
    }
    if (ix == 0) {
        return (m & 1) ? -pi / 2 : pi / 2;
    }
    if (ix == 0x7f800000) {
        if (iy == 0x7f800000) {
            switch (m) {
            case 0:
                return pi / 4;
            case 1:
                return -pi / 4;
            case 2:
                return 3 * pi / 4;
            default:
                return -3 * pi / 4;
            }
        }
        switch (m) {
        case 0:
            return 0.0f;
        case 1:
            return -0.0f;
        case 2:
            return pi;
        default:
            return -pi;
        }
    }
    if (ix + (26 << 23) < iy || iy == 0x7f800000) {
        return (m & 1) ? -pi / 2 : pi / 2;
    }
    if ((m & 2) && iy + (26 << 23) < ix) {
        z = 0.0f;
    } else {
        z = leg_atan32(leg_fabs32(y / x));
    }
    switch (m) {
    case 0:
        return z;
    case 1:
        return -z;
    case 2:
        return pi - (z - pi_lo);
    default:
        return (z - pi_lo) - pi;
    }
}
/*@ end */

/*@ expm1_64 needs bits64 */
/* e^x − 1 in double precision (musl's expm1, from FreeBSD's s_expm1.c). */
static inline double leg_expm1_64(double x) {
    static const double o_threshold = 7.09782712893383973096e+02, ln2_hi = 6.93147180369123816490e-01,
                        ln2_lo = 1.90821492927058770002e-10, invln2 = 1.44269504088896338700e+00,
                        Q1 = -3.33333333333331316428e-02, Q2 = 1.58730158725481460165e-03,
                        Q3 = -7.93650757867487942473e-05, Q4 = 4.00821782732936239552e-06,
                        Q5 = -2.01099218183624371326e-07;
    double hi, lo, c, t, e, hfx, hxs, r1, twopk, y;
    int32_t k;
    uint64_t u = leg_bits64(x);
    uint32_t hx = (uint32_t)(u >> 32) & 0x7fffffff;
    int sign = (int)(u >> 63);
    if (hx >= 0x4043687A) {
        if (x != x) {
            return x;
        }
        if (sign) {
            return -1.0;
        }
        if (x > o_threshold) {
            return x * 0x1p1023;
        }
    }
    if (hx > 0x3fd62e42) {
        if (hx < 0x3FF0A2B2) {
            if (!sign) {
                hi = x - ln2_hi;
                lo = ln2_lo;
                k = 1;
            } else {
                hi = x + ln2_hi;
                lo = -ln2_lo;
                k = -1;
            }
        } else {
            k = (int32_t)(invln2 * x + (sign ? -0.5 : 0.5));
            t = (double)k;
            hi = x - t * ln2_hi;
            lo = t * ln2_lo;
        }
        x = hi - lo;
        c = (hi - x) - lo;
    } else if (hx < 0x3c900000) {
        return x;
    } else {
        c = 0.0;
        k = 0;
    }
    hfx = 0.5 * x;
    hxs = x * hfx;
    r1 = 1.0 + hxs * (Q1 + hxs * (Q2 + hxs * (Q3 + hxs * (Q4 + hxs * Q5))));
    t = 3.0 - r1 * hfx;
    e = hxs * ((r1 - t) / (6.0 - x * t));
    if (k == 0) {
        return x - (x * e - hxs);
    }
    e = x * (e - c) - c;
    e -= hxs;
    if (k == -1) {
        return 0.5 * (x - e) - 0.5;
    }
    if (k == 1) {
        if (x < -0.25) {
            return -2.0 * (e - (x + 0.5));
        }
        return 1.0 + 2.0 * (x - e);
    }
    twopk = leg_from_bits64((uint64_t)(0x3ff + k) << 52);
    if (k < 0 || k > 56) {
        y = x - e + 1.0;
        if (k == 1024) {
            y = y * 2.0 * 0x1p1023;
        } else {
            y = y * twopk;
        }
        return y - 1.0;
    }
    if (k < 20) {
        return (x - e + (1.0 - leg_from_bits64((uint64_t)(0x3ff - k) << 52))) * twopk;
    }
    return (x - (e + leg_from_bits64((uint64_t)(0x3ff - k) << 52)) + 1.0) * twopk;
}
/*@ end */

/*@ tanh64 needs bits64 expm1_64 */
/* tanh in double precision (musl's tanh): (e^2x − 1) / (e^2x + 1) through expm1. */
static inline double leg_tanh64(double x) {
    uint64_t u = leg_bits64(x);
    int sign = (int)(u >> 63);
    uint32_t w;
    double t;
    u &= 0x7fffffffffffffffULL;
    x = leg_from_bits64(u);
    w = (uint32_t)(u >> 32);
    if (w > 0x3fe193ea) {
        if (w > 0x40340000) {
            t = 1.0 - 0.0 / x;
        } else {
            t = leg_expm1_64(2.0 * x);
            t = 1.0 - 2.0 / (t + 2.0);
        }
    } else if (w > 0x3fd058ae) {
        t = leg_expm1_64(2.0 * x);
        t = t / (t + 2.0);
    } else if (w >= 0x00100000) {
        t = leg_expm1_64(-2.0 * x);
        t = -t / (t + 2.0);
    } else {
        t = x;
    }
    return sign ? -t : t;
}
/*@ end */

/*@ expm1_32 needs bits32 */
/* e^x − 1 in single precision (musl's expm1f, from FreeBSD's s_expm1f.c). */
static inline float leg_expm1_32(float x) {
    static const float ln2_hi = 6.9313812256e-01f, ln2_lo = 9.0580006145e-06f, inv_ln2 = 1.4426950216e+00f,
                       Q1 = -3.3333212137e-2f, Q2 = 1.5807170421e-3f;
    float hi, lo, c = 0.0f, t, e, hfx, hxs, r1, twopk, y;
    int32_t k;
    uint32_t hx = leg_bits32(x);
    int sign = (int)(hx >> 31);
    hx &= 0x7fffffff;
    if (hx >= 0x4195b844) {
        if (hx > 0x7f800000) {
            return x;
        }
        if (sign) {
            return -1.0f;
        }
        if (hx > 0x42b17217) {
            return x * 0x1p127f;
        }
    }
    if (hx > 0x3eb17218) {
        if (hx < 0x3F851592) {
            if (!sign) {
                hi = x - ln2_hi;
                lo = ln2_lo;
                k = 1;
            } else {
                hi = x + ln2_hi;
                lo = -ln2_lo;
                k = -1;
            }
        } else {
            k = (int32_t)(inv_ln2 * x + (sign ? -0.5f : 0.5f));
            t = (float)k;
            hi = x - t * ln2_hi;
            lo = t * ln2_lo;
        }
        x = hi - lo;
        c = (hi - x) - lo;
    } else if (hx < 0x33000000) {
        return x;
    } else {
        k = 0;
    }
    hfx = 0.5f * x;
    hxs = x * hfx;
    r1 = 1.0f + hxs * (Q1 + hxs * Q2);
    t = 3.0f - r1 * hfx;
    e = hxs * ((r1 - t) / (6.0f - x * t));
    if (k == 0) {
        return x - (x * e - hxs);
    }
    e = x * (e - c) - c;
    e -= hxs;
    if (k == -1) {
        return 0.5f * (x - e) - 0.5f;
    }
    if (k == 1) {
        if (x < -0.25f) {
            return -2.0f * (e - (x + 0.5f));
        }
        return 1.0f + 2.0f * (x - e);
    }
    twopk = leg_from_bits32((uint32_t)(0x7f + k) << 23);
    if (k < 0 || k > 56) {
        y = x - e + 1.0f;
        if (k == 128) {
            y = y * 2.0f * 0x1p127f;
        } else {
            y = y * twopk;
        }
        return y - 1.0f;
    }
    if (k < 23) {
        return (x - e + (1.0f - leg_from_bits32((uint32_t)(0x7f - k) << 23))) * twopk;
    }
    return (x - (e + leg_from_bits32((uint32_t)(0x7f - k) << 23)) + 1.0f) * twopk;
}
/*@ end */

/*@ tanh32 needs bits32 expm1_32 */
/* tanh in single precision (musl's tanhf), in f32 throughout. */
static inline float leg_tanh32(float x) {
    uint32_t w = leg_bits32(x);
    int sign = (int)(w >> 31);
    float t;
    w &= 0x7fffffff;
    x = leg_from_bits32(w);
    if (w > 0x3f0c9f54) {
        if (w > 0x41200000) {
            t = 1.0f + 0.0f / x;
        } else {
            t = leg_expm1_32(2.0f * x);
            t = 1.0f - 2.0f / (t + 2.0f);
        }
    } else if (w > 0x3e82c578) {
        t = leg_expm1_32(2.0f * x);
        t = t / (t + 2.0f);
    } else if (w >= 0x00800000) {
        t = leg_expm1_32(-2.0f * x);
        t = -t / (t + 2.0f);
    } else {
        t = x;
    }
    return sign ? -t : t;
}
/*@ end */

/*@ sign64 */
/* −1, 0 or 1 (0 for ±0 and NaN): two comparisons, no branch. */
static inline double leg_sign64(double x) {
    return (double)((x > 0.0) - (x < 0.0));
}
/*@ end */

/*@ sign32 */
static inline float leg_sign32(float x) {
    return (float)((x > 0.0f) - (x < 0.0f));
}
/*@ end */
