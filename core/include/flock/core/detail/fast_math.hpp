#pragma once
// Vectorisable elementwise helpers for the MRF hot path (Eigen arrays only).

#include <Eigen/Core>

#include <numbers>
#include <type_traits>

namespace flock::core::detail {

/// x < edge ? then : otherwise, elementwise: one compare and one blend per packet (Eigen 3.4's
/// select() is a scalar loop, which made the exp calls around it scalar too).
template <typename S>
struct BelowSelectOp {
  S edge;
  S operator()(const S& x, const S& then, const S& otherwise) const { return x < edge ? then : otherwise; }
  template <typename Packet>
  Packet packetOp(const Packet& x, const Packet& then, const Packet& otherwise) const {
    namespace ei = Eigen::internal;
    return ei::pselect(ei::pcmp_lt(x, ei::pset1<Packet>(edge)), then, otherwise);
  }
};

template <typename X, typename A, typename B>
auto select_below(const Eigen::ArrayBase<X>& x, typename X::Scalar edge, const Eigen::ArrayBase<A>& then,
                  const Eigen::ArrayBase<B>& otherwise) {
  using Op = BelowSelectOp<typename X::Scalar>;
  return Eigen::CwiseTernaryOp<Op, const X, const A, const B>(x.derived(), then.derived(), otherwise.derived(),
                                                              Op{edge});
}

/// out = acos(x) for x in [-1, 1], by Abramowitz & Stegun 4.4.46 (|error| ≤ 2e-8 rad in exact
/// arithmetic; float storage adds its own rounding). Branch-free, so Eigen vectorises it, and it
/// writes into `out` without temporaries; std::acos is scalar and dominated the pair-energy cost.
/// `x` and `out` must be distinct plain arrays of the same shape.
template <typename ArrayT>
inline void fast_acos(const ArrayT& x, ArrayT& out) {
  using S = typename ArrayT::Scalar;
  out = x.abs().min(S(1));
  out = (S(1) - out).sqrt() *
        (((((((S(-0.0012624911) * out + S(0.0066700901)) * out - S(0.0170881256)) * out + S(0.0308918810)) * out -
             S(0.0501743046)) * out + S(0.0889789874)) * out - S(0.2145988016)) * out + S(1.5707963050));
  out = select_below(x, S(0), S(std::numbers::pi) - out, out);  // acos(x) = π − acos(−x)
}

/// exp(x) in float, elementwise, as an Eigen functor (FastExpOp) with a packet path: Cephes' expf
/// (the range reduction x = n·ln2 + r, |r| ≤ ln2/2, in two parts, and its degree-7 polynomial,
/// within 2 ulp of std::exp) with 2^n made by shifting n into the exponent field; the argument
/// is first clamped to [−86, 88], so 2^n stays a normal float (exp(−86) ≈ 4e-38 stands for
/// anything smaller, exp(88) ≈ 1.7e38 for anything larger). Eigen's own float exp takes about
/// three times the instructions (a ldexp safe over every exponent, and its own clamps); four of
/// these per candidate pair dominated the pair tables.
struct FastExpOp {
  template <typename Packet>
  Packet packetOp(const Packet& x_in) const {
    namespace ei = Eigen::internal;
    using PacketI = typename ei::unpacket_traits<Packet>::integer_packet;
    const Packet x = ei::pmin(ei::pmax(x_in, ei::pset1<Packet>(-86.0f)), ei::pset1<Packet>(88.0f));
    // t = x·log2(e) + 1.5·2^23 + 127 rounds n = round(x·log2(e)) into t's low mantissa bits, and
    // n + 127 (the biased exponent of 2^n, in [3, 254]) into bits 0–8 of t's bit pattern.
    const Packet magic = ei::pset1<Packet>(12582912.0f + 127.0f);
    const Packet t = ei::pmadd(x, ei::pset1<Packet>(1.44269504088896341f), magic);
    const Packet n = ei::psub(t, magic);
    Packet r = ei::pmadd(n, ei::pset1<Packet>(-0.693359375f), x);  // ln2 = 0.693359375 − 2.12194440e-4
    r = ei::pmadd(n, ei::pset1<Packet>(2.12194440e-4f), r);
    Packet y = ei::pset1<Packet>(1.9875691500e-4f);
    y = ei::pmadd(y, r, ei::pset1<Packet>(1.3981999507e-3f));
    y = ei::pmadd(y, r, ei::pset1<Packet>(8.3334519073e-3f));
    y = ei::pmadd(y, r, ei::pset1<Packet>(4.1665795894e-2f));
    y = ei::pmadd(y, r, ei::pset1<Packet>(1.6666665459e-1f));
    y = ei::pmadd(y, r, ei::pset1<Packet>(5.0000001201e-1f));
    y = ei::padd(ei::pmadd(y, ei::pmul(r, r), r), ei::pset1<Packet>(1.0f));
    const Packet two_n = ei::preinterpret<Packet>(ei::plogical_shift_left<23>(ei::preinterpret<PacketI>(t)));
    return ei::pmul(y, two_n);
  }
  /// One value, through the packet path (one implementation).
  float operator()(float x) const {
    using Packet = Eigen::internal::packet_traits<float>::type;
    return Eigen::internal::pfirst(packetOp(Eigen::internal::pset1<Packet>(x)));
  }
};

/// exp(z) for z in [0, kSmallExpMax] only, in float, by its Taylor polynomial of degree 6 (the
/// remainder z^7/7!·e^z is below 1.6e-8 relative there, under float's 6e-8 resolution): six
/// multiply-adds where FastExpOp takes seventeen operations. Ψ_align's exponent |v'|·t_p·Δθ/k_l
/// stays in this range for the allowed labels at the paper's parameters (v_max·t_p·π/k_l = 0.165
/// at v_max = 0.35 m/s, t_p = 0.6 s, k_l = 4); the MRF step checks that bound before using it.
inline constexpr float kSmallExpMax = 0.25f;
struct SmallExpOp {
  template <typename Packet>
  Packet packetOp(const Packet& z) const {
    namespace ei = Eigen::internal;
    Packet y = ei::pset1<Packet>(1.0f / 720.0f);
    y = ei::pmadd(y, z, ei::pset1<Packet>(1.0f / 120.0f));
    y = ei::pmadd(y, z, ei::pset1<Packet>(1.0f / 24.0f));
    y = ei::pmadd(y, z, ei::pset1<Packet>(1.0f / 6.0f));
    y = ei::pmadd(y, z, ei::pset1<Packet>(0.5f));
    y = ei::pmadd(y, z, ei::pset1<Packet>(1.0f));
    return ei::pmadd(y, z, ei::pset1<Packet>(1.0f));
  }
  /// One value, through the packet path (one implementation).
  float operator()(float z) const {
    using Packet = Eigen::internal::packet_traits<float>::type;
    return Eigen::internal::pfirst(packetOp(Eigen::internal::pset1<Packet>(z)));
  }
};

/// exp of a float array expression by FastExpOp (a lazy expression).
template <typename Derived>
auto fast_exp(const Eigen::ArrayBase<Derived>& x) {
  static_assert(std::is_same_v<typename Derived::Scalar, float>, "FastExpOp is single precision");
  return x.unaryExpr(FastExpOp{});
}

/// The exp of exp_of (potentials.hpp) restricted to arguments in [0, kSmallExpMax], by SmallExpOp.
struct SmallExp {
  template <typename Derived>
  auto operator()(const Eigen::ArrayBase<Derived>& z) const {
    static_assert(std::is_same_v<typename Derived::Scalar, float>, "SmallExpOp is single precision");
    return z.unaryExpr(SmallExpOp{});
  }
};

}  // namespace flock::core::detail

namespace Eigen::internal {
template <typename S>
struct functor_traits<flock::core::detail::BelowSelectOp<S>> {
  enum { Cost = 2 * NumTraits<S>::AddCost, PacketAccess = packet_traits<S>::Vectorizable };
};
template <>
struct functor_traits<flock::core::detail::FastExpOp> {
  enum { Cost = 20 * NumTraits<float>::MulCost, PacketAccess = packet_traits<float>::Vectorizable };
};
template <>
struct functor_traits<flock::core::detail::SmallExpOp> {
  enum { Cost = 6 * NumTraits<float>::MulCost, PacketAccess = packet_traits<float>::Vectorizable };
};
}  // namespace Eigen::internal
