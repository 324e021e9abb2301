//! The cooling schedule of Huang, Romeo and Sangiovanni-Vincentelli (HRSV, ICCAD 1986), as the
//! proposal uses it (Sec 7.4, Eq. 14–15), with White's start temperature.

/// White's start temperature (proposal Eq. 14): T0 = −3σ∞ / ln(accept), where σ∞ is the standard
/// deviation of the cost over moves at infinite temperature and `accept` the acceptance ratio
/// wanted there.
pub fn white_start_temperature(sigma_infinity: f64, accept: f64) -> f64 {
    -3.0 * sigma_infinity / accept.ln()
}

/// The HRSV update (proposal Eq. 15): T(i+1) = T(i)·exp(−λ·T(i)/σ(i)), σ(i) the standard deviation
/// of the costs accepted at T(i). The exponent is a first-order step (the mean cost should fall
/// by about λσ per temperature); far above σ it would quench in one step, so the factor is kept
/// at or above `min_factor`. With σ(i) = 0 (nothing moved) the factor is `min_factor`.
pub fn hrsv_next_temperature(t: f64, sigma: f64, lambda: f64, min_factor: f64) -> f64 {
    let factor = if sigma > 0.0 { (-lambda * t / sigma).exp() } else { 0.0 };
    t * factor.max(min_factor)
}

/// Population standard deviation; 0 for fewer than two values.
pub fn standard_deviation(values: &[f64]) -> f64 {
    if values.len() < 2 {
        return 0.0;
    }
    let n = values.len() as f64;
    let mean = values.iter().sum::<f64>() / n;
    (values.iter().map(|v| (v - mean).powi(2)).sum::<f64>() / n).sqrt()
}

#[cfg(test)]
#[allow(clippy::float_cmp, reason = "the tests compare results bit for bit")]
mod tests {
    use super::*;

    #[test]
    fn white_temperature_accepts_the_wanted_share_of_three_sigma_uphill_moves() {
        let t0 = white_start_temperature(2.0, 0.85);
        assert!(((-3.0 * 2.0 / t0).exp() - 0.85).abs() < 1e-12);
    }

    #[test]
    fn hrsv_cools_faster_when_the_accepted_costs_spread_less() {
        let wide = hrsv_next_temperature(1.0, 10.0, 0.7, 0.0);
        let narrow = hrsv_next_temperature(1.0, 1.0, 0.7, 0.0);
        assert!((wide - (-0.07f64).exp()).abs() < 1e-12);
        assert!(narrow < wide && narrow > 0.0);
        assert_eq!(hrsv_next_temperature(1.0, 1e-6, 0.7, 0.5), 0.5);
        assert_eq!(hrsv_next_temperature(1.0, 0.0, 0.7, 0.25), 0.25);
    }

    #[test]
    fn standard_deviation_of_known_values() {
        assert_eq!(standard_deviation(&[1.0]), 0.0);
        assert!((standard_deviation(&[2.0, 4.0, 4.0, 4.0, 5.0, 5.0, 7.0, 9.0]) - 2.0).abs() < 1e-12);
    }
}
