#pragma once
// A sum of doubles that does not depend on the order of its terms: each term
// is added exactly into a fixed-point integer spanning the whole double range
// (a long accumulator, after Kulisch), and value() rounds the exact total to
// a double in one fixed way. Two sums of the same terms, in any order, split
// into parts in any way and the parts added (operator+=, or digit by digit
// across processes: digits()), give the same bits.
//
// Why: a scene split across processes sums its energy budget's terms in
// pieces whose number and membership depend on the split
// (scene/integration.hpp, scene/observe.hpp); in id order the budget must not
// (the state does not either).
//
// The integer is 67 digits of 32 bits, digit k worth 2^(32 k - 1074), held in
// int64 so that 2^30 terms can be added before the carries are propagated
// (which add() does then by itself). value() is the exact total rounded to
// within one ulp (the three highest digits; a lower one does not round it
// up), not always to the nearest double: the same bits for the same total is
// what is promised. A non-finite term makes value() NaN.
#include <array>
#include <bit>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <limits>

namespace tellin {

class exact_sum {
public:
    static constexpr std::size_t digit_count = 67;  // 2098 bits of the double range, 46 of headroom
    using digits_type = std::array<std::int64_t, digit_count>;

    exact_sum& operator+=(double x) {
        add(x, false);
        return *this;
    }
    exact_sum& operator-=(double x) {
        add(x, true);
        return *this;
    }
    /// Another sum's terms added to this one's.
    exact_sum& operator+=(const exact_sum& o) {
        normalize();
        exact_sum other = o;
        other.normalize();
        for (std::size_t k = 0; k < digit_count; ++k) digits_[k] += other.digits_[k];
        non_finite_ = non_finite_ || o.non_finite_;
        pending_ = 1;  // digits up to 2 * 2^32: carried at the next normalize
        return *this;
    }

    /// The carries propagated: every digit below the top in [0, 2^32), the
    /// top one signed. The digits of equal totals are then equal, and sums of
    /// up to 2^30 such digit arrays (one per process) fit, for add_digits.
    void normalize() {
        if (pending_ == 0) return;
        std::int64_t carry = 0;
        for (std::size_t k = 0; k + 1 < digit_count; ++k) {
            const std::int64_t v = digits_[k] + carry;
            carry = v >> 32;  // arithmetic shift: floor division by 2^32
            digits_[k] = v - carry * (std::int64_t(1) << 32);
        }
        digits_[digit_count - 1] += carry;
        pending_ = 0;
    }
    /// The normalized digits, for a sum across processes digit by digit
    /// (MPI_SUM on int64), read back with add_digits.
    [[nodiscard]] const digits_type& digits() {
        normalize();
        return digits_;
    }
    [[nodiscard]] bool non_finite() const { return non_finite_; }
    /// Replaces the digits with `d` (a digit-wise sum of normalized digits).
    void assign_digits(const digits_type& d, bool non_finite) {
        digits_ = d;
        non_finite_ = non_finite;
        pending_ = 1;
    }

    /// The exact total, rounded in one fixed way (see the top).
    [[nodiscard]] double value() const {
        if (non_finite_) return std::numeric_limits<double>::quiet_NaN();
        exact_sum n = *this;
        n.normalize();
        const bool negative = n.digits_[digit_count - 1] < 0;
        if (negative) n.negate();
        std::size_t top = digit_count;
        while (top > 0 && n.digits_[top - 1] == 0) --top;
        if (top == 0) return 0.0;
        double v = 0;
        for (std::size_t k = top; k-- > 0 && k + 3 >= top;) v += std::ldexp(double(n.digits_[k]), int(32 * k) - 1074);
        return negative ? -v : v;
    }

private:
    void add(double x, bool subtract) {
        const auto bits = std::bit_cast<std::uint64_t>(x);
        const auto exponent = int((bits >> 52) & 0x7ff);
        if (exponent == 0x7ff) {
            non_finite_ = true;
            return;
        }
        std::uint64_t mantissa = bits & ((std::uint64_t(1) << 52) - 1);
        if (exponent != 0) mantissa |= std::uint64_t(1) << 52;
        if (mantissa == 0) return;
        // x = mantissa 2^(position - 1074): position 0 for subnormals
        const int position = exponent == 0 ? 0 : exponent - 1;
        const auto k = std::size_t(position / 32);
        // mantissa << shift spans up to 85 bits: its low 64 and the rest
        const int shift = position % 32;
        const std::uint64_t low = mantissa << shift, high = shift == 0 ? 0 : mantissa >> (64 - shift);
        const auto d0 = std::int64_t(low & 0xffffffffu);
        const auto d1 = std::int64_t(low >> 32);
        const auto d2 = std::int64_t(high);
        const bool negative = (bits >> 63) != subtract;
        if (negative) {
            digits_[k] -= d0, digits_[k + 1] -= d1, digits_[k + 2] -= d2;
        } else {
            digits_[k] += d0, digits_[k + 1] += d1, digits_[k + 2] += d2;
        }
        if (++pending_ == (std::uint64_t(1) << 30)) normalize();
    }
    // -total, from normalized digits: the magnitude of a negative total
    void negate() {
        for (auto& d : digits_) d = -d;
        pending_ = 1;
        normalize();
    }

    digits_type digits_{};
    std::uint64_t pending_ = 0;  // terms added since the last normalize
    bool non_finite_ = false;
};

}  // namespace tellin
