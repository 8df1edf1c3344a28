#pragma once
// The paper's two fits (section 3.4, figures 5b, 9b, 12).
//
//  1. Through the origin:  dy/L = alpha dN_c   (figure 5b; paper alpha = 8.63e-6)
//       alpha = sum x y / sum x^2,
//       se(alpha)^2 = s^2 / sum x^2,  s^2 = sum (y - alpha x)^2 / (N - 1).
//  2. Master curve, eq. (3.3):  dy/L = alpha dN_c - beta (T_c/T)^n
//     with alpha held at the value of fit 1; beta, n by Levenberg-Marquardt on
//     r_i = y_i - alpha x_i + beta u_i^n (u = T_c/T > 0; paper beta = 0.24,
//     n = 0.44). Uncertainties from the covariance s^2 (J^T J)^-1,
//     s^2 = SSR / (N - 2), at the minimum.
#include <tellin/core/error.hpp>

#include <Eigen/Dense>

#include <cmath>
#include <cstddef>
#include <vector>

namespace tellin::analysis {

struct origin_fit {
    double alpha = 0, alpha_se = 0;
    double r2 = 0;  // 1 - SSR / sum y^2 (uncentred, as the line has no intercept)
};

inline origin_fit fit_through_origin(const std::vector<double>& x, const std::vector<double>& y) {
    if (x.size() != y.size() || x.size() < 2)
        fail("fit_through_origin: need >= 2 points of (x, y), got {} and {}", x.size(), y.size());
    double sxx = 0, sxy = 0, syy = 0;
    for (std::size_t i = 0; i < x.size(); ++i) {
        sxx += x[i] * x[i];
        sxy += x[i] * y[i];
        syy += y[i] * y[i];
    }
    if (!(sxx > 0)) fail("fit_through_origin: all x are zero");
    origin_fit f;
    f.alpha = sxy / sxx;
    double ssr = 0;
    for (std::size_t i = 0; i < x.size(); ++i) ssr += (y[i] - f.alpha * x[i]) * (y[i] - f.alpha * x[i]);
    f.alpha_se = std::sqrt(ssr / double(x.size() - 1) / sxx);
    f.r2 = syy > 0 ? 1 - ssr / syy : 1;
    return f;
}

struct master_fit {
    double beta = 0, n = 0;
    double beta_se = 0, n_se = 0, correlation = 0;  // from the covariance
    double ssr = 0;
    int iterations = 0;
    bool converged = false;
};

/// Fit beta, n of dy/L = alpha dN_c - beta (T_c/T)^n with alpha fixed.
/// x = dN_c, u = T_c/T (> 0), y = dy/L.
/// start = (beta0, n0); NaN (default): the log-linear fit of the positive g.
inline master_fit fit_master_curve(const std::vector<double>& x, const std::vector<double>& u,
                                   const std::vector<double>& y, double alpha, int max_iterations = 200,
                                   Eigen::Vector2d start = Eigen::Vector2d::Constant(std::nan(""))) {
    const std::size_t m = y.size();
    if (x.size() != m || u.size() != m || m < 3)
        fail("fit_master_curve: need >= 3 points with x, u, y of the same length");
    for (double v : u)
        if (!(v > 0)) fail("fit_master_curve: T_c/T = {} must be > 0", v);
    // g_i = alpha x_i - y_i = beta u_i^n; start from the log-linear fit of the positive g
    Eigen::VectorXd g(m);
    for (std::size_t i = 0; i < m; ++i) g[i] = alpha * x[i] - y[i];
    Eigen::Vector2d p(0.1, 0.5);
    if (std::isfinite(start[0]) && std::isfinite(start[1]))
        p = start;
    else {
        double sl = 0, sg = 0, sll = 0, slg = 0, k = 0;
        for (std::size_t i = 0; i < m; ++i)
            if (g[i] > 0) {
                const double l = std::log(u[i]), lg = std::log(g[i]);
                sl += l, sg += lg, sll += l * l, slg += l * lg, ++k;
            }
        const double det = k * sll - sl * sl;
        if (k >= 2 && std::abs(det) > 1e-300) {
            p[1] = (k * slg - sl * sg) / det;
            p[0] = std::exp((sg - p[1] * sl) / k);
        }
    }
    auto residuals = [&](const Eigen::Vector2d& q, Eigen::VectorXd& r, Eigen::MatrixXd* J) {
        r.resize(m);
        if (J) J->resize(m, 2);
        for (std::size_t i = 0; i < m; ++i) {
            const double un = std::pow(u[i], q[1]);
            r[i] = q[0] * un - g[i];
            if (J) {
                (*J)(i, 0) = un;
                (*J)(i, 1) = q[0] * un * std::log(u[i]);
            }
        }
    };
    Eigen::VectorXd r;
    Eigen::MatrixXd J;
    residuals(p, r, &J);
    double ssr = r.squaredNorm(), lambda = 1e-3;
    master_fit f;
    for (f.iterations = 0; f.iterations < max_iterations; ++f.iterations) {
        const Eigen::Matrix2d A = J.transpose() * J;
        const Eigen::Vector2d b = -J.transpose() * r;
        bool improved = false;
        for (int tries = 0; tries < 30 && !improved; ++tries) {
            Eigen::Matrix2d D = A;
            D.diagonal() += lambda * A.diagonal().cwiseMax(1e-300);  // Marquardt's scaling
            const Eigen::Vector2d step = D.ldlt().solve(b);
            Eigen::VectorXd r2;
            residuals(p + step, r2, nullptr);
            const double s2 = r2.squaredNorm();
            if (std::isfinite(s2) && s2 <= ssr) {
                const double drop = ssr - s2;
                p += step;
                residuals(p, r, &J);
                ssr = s2;
                lambda = std::max(lambda / 10, 1e-12);
                improved = true;
                if (step.norm() <= 1e-12 * (p.norm() + 1e-12) || drop <= 1e-15 * (ssr + 1e-300)) f.converged = true;
            } else {
                lambda *= 10;
            }
        }
        if (!improved) f.converged = true;  // no downhill step left: at the minimum to round-off
        if (f.converged) break;
    }
    f.beta = p[0];
    f.n = p[1];
    f.ssr = ssr;
    const Eigen::Matrix2d cov = (ssr / double(m - 2)) * (J.transpose() * J).inverse();
    f.beta_se = std::sqrt(cov(0, 0));
    f.n_se = std::sqrt(cov(1, 1));
    f.correlation = f.beta_se > 0 && f.n_se > 0 ? cov(0, 1) / (f.beta_se * f.n_se) : 0.0;
    return f;
}

}  // namespace tellin::analysis
