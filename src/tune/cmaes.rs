//! CMA-ES with an ask/tell interface: the (mu/mu_w, lambda)-CMA-ES of
//! N. Hansen, "The CMA Evolution Strategy: A Tutorial" (arXiv:1604.00772),
//! with the default parameters of its Table 1 and positive weights only (no
//! active CMA).
//!
//! Written here rather than taken from the `cmaes` crate (0.2.2): that crate
//! evaluates the population inside `CMAES::next()` through a callback
//! (in parallel only through rayon) and has no ask/tell split, so a
//! population could not be handed out as a batch to our own thread pool
//! (whose threads keep imported FMUs) or to Dask tasks driven from a Python
//! client that holds the optimiser's state between batches.
//!
//! Reproducibility: generation g's draws come from `Rng::for_run(seed, g)`,
//! so its points depend on (seed, g, state) alone, and the update is plain
//! sequential arithmetic (ties ranked by index): the same inputs and told
//! values give bit-identical points on any machine and in any executor.

use nalgebra::{DMatrix, DVector, SymmetricEigen};

use crate::sweep::Rng;

/// The default population size 4 + floor(3 ln n).
pub fn default_population(n: usize) -> usize {
    4 + (3.0 * (n.max(1) as f64).ln()).floor() as usize
}

/// R -> [0, 1]: the triangle wave (period 2) that reflects a coordinate at
/// the box's faces (0.3 -> 0.3, 1.2 -> 0.8, -0.1 -> 0.1, 2.3 -> 0.3). The
/// tuner evaluates mirror(x) of each asked point, keeps x for the update.
/// NaN for a non-finite `u`.
pub fn mirror(u: f64) -> f64 {
    // rem_euclid is exact, so [0, 1] maps to itself bit for bit; it may
    // round to 2.0 for a tiny negative u, which the reflection sends to 0.
    let r = u.rem_euclid(2.0);
    if r > 1.0 {
        2.0 - r
    } else {
        r
    }
}

/// The points of the generation asked and not yet told.
#[derive(Clone, Debug)]
struct Pending {
    /// The standard normal draws z_k.
    z: Vec<DVector<f64>>,
    /// y_k = B D z_k (the steps, before sigma).
    y: Vec<DVector<f64>>,
    /// x_k = m + sigma y_k, as handed out.
    x: Vec<Vec<f64>>,
}

#[derive(Clone, Debug)]
pub struct Cmaes {
    n: usize,
    lambda: usize,
    /// The recombination weights w_1..w_mu (positive, sum 1).
    weights: Vec<f64>,
    mu_eff: f64,
    c_sigma: f64,
    d_sigma: f64,
    c_c: f64,
    c_1: f64,
    c_mu: f64,
    /// E||N(0, I)||.
    chi_n: f64,
    seed: u64,
    generation: usize,
    mean: DVector<f64>,
    sigma: f64,
    p_sigma: DVector<f64>,
    p_c: DVector<f64>,
    c: DMatrix<f64>,
    /// C = B diag(d)^2 B^T.
    b: DMatrix<f64>,
    d: DVector<f64>,
    pending: Option<Pending>,
}

impl Cmaes {
    /// `mean`: the start point (n >= 1 coordinates), `sigma` > 0 the initial
    /// step, `lambda` >= 2 the population, `seed` the generator's seed.
    pub fn new(mean: &[f64], sigma: f64, lambda: usize, seed: u64) -> Result<Self, String> {
        if mean.is_empty() {
            return Err("CMA-ES: the start point has no coordinates".into());
        }
        if let Some(i) = mean.iter().position(|v| !v.is_finite()) {
            return Err(format!(
                "CMA-ES: start point coordinate {i} is {} (not finite)",
                mean[i]
            ));
        }
        if !(sigma.is_finite() && sigma > 0.0) {
            return Err(format!("CMA-ES: sigma is {sigma}, must be finite and > 0"));
        }
        if lambda < 2 {
            return Err(format!("CMA-ES: population {lambda}, must be >= 2"));
        }
        let n = mean.len();
        let nf = n as f64;
        let mu = lambda / 2;
        let raw: Vec<f64> = (1..=mu)
            .map(|i| ((lambda as f64 + 1.0) / 2.0).ln() - (i as f64).ln())
            .collect();
        let total: f64 = raw.iter().sum();
        let weights: Vec<f64> = raw.iter().map(|w| w / total).collect();
        let mu_eff = 1.0 / weights.iter().map(|w| w * w).sum::<f64>();
        let c_sigma = (mu_eff + 2.0) / (nf + mu_eff + 5.0);
        let d_sigma = 1.0 + 2.0 * (((mu_eff - 1.0) / (nf + 1.0)).sqrt() - 1.0).max(0.0) + c_sigma;
        let c_c = (4.0 + mu_eff / nf) / (nf + 4.0 + 2.0 * mu_eff / nf);
        let alpha_cov = 2.0;
        let c_1 = alpha_cov / ((nf + 1.3).powi(2) + mu_eff);
        let c_mu = (1.0 - c_1).min(
            alpha_cov * (mu_eff - 2.0 + 1.0 / mu_eff)
                / ((nf + 2.0).powi(2) + alpha_cov * mu_eff / 2.0),
        );
        let chi_n = nf.sqrt() * (1.0 - 1.0 / (4.0 * nf) + 1.0 / (21.0 * nf * nf));
        Ok(Self {
            n,
            lambda,
            weights,
            mu_eff,
            c_sigma,
            d_sigma,
            c_c,
            c_1,
            c_mu,
            chi_n,
            seed,
            generation: 0,
            mean: DVector::from_column_slice(mean),
            sigma,
            p_sigma: DVector::zeros(n),
            p_c: DVector::zeros(n),
            c: DMatrix::identity(n, n),
            b: DMatrix::identity(n, n),
            d: DVector::from_element(n, 1.0),
            pending: None,
        })
    }

    pub fn dimension(&self) -> usize {
        self.n
    }

    pub fn lambda(&self) -> usize {
        self.lambda
    }

    /// The generations told so far.
    pub fn generation(&self) -> usize {
        self.generation
    }

    pub fn mean(&self) -> &[f64] {
        self.mean.as_slice()
    }

    pub fn sigma(&self) -> f64 {
        self.sigma
    }

    /// The next generation's lambda points (each n coordinates, unbounded).
    /// Calling ask twice without tell returns the same points (the draw is
    /// made once per generation).
    pub fn ask(&mut self) -> Vec<Vec<f64>> {
        if let Some(p) = &self.pending {
            return p.x.clone();
        }
        let mut rng = Rng::for_run(self.seed, self.generation as u64);
        let (mut z, mut y, mut x) = (Vec::new(), Vec::new(), Vec::new());
        for _ in 0..self.lambda {
            let zk = DVector::from_fn(self.n, |_, _| rng.normal());
            let yk = &self.b * zk.component_mul(&self.d);
            x.push((&self.mean + self.sigma * &yk).as_slice().to_vec());
            z.push(zk);
            y.push(yk);
        }
        self.pending = Some(Pending { z, y, x: x.clone() });
        x
    }

    /// The objective values of the asked points, in the order ask returned
    /// them (lower is better). +inf is allowed (ranks last); ties are broken
    /// by the point's index, so the update is deterministic.
    pub fn tell(&mut self, values: &[f64]) -> Result<(), String> {
        let Some(pending) = &self.pending else {
            return Err("CMA-ES: tell without a pending ask".into());
        };
        if values.len() != self.lambda {
            return Err(format!(
                "CMA-ES: told {} values, the population is {}",
                values.len(),
                self.lambda
            ));
        }
        if let Some(i) = values.iter().position(|v| v.is_nan()) {
            return Err(format!("CMA-ES: value {i} is NaN"));
        }
        let mut order: Vec<usize> = (0..self.lambda).collect();
        // No NaN is left, so partial_cmp is total; the index breaks ties.
        order.sort_by(|&i, &j| {
            let by_value = values[i].partial_cmp(&values[j]);
            by_value
                .unwrap_or(std::cmp::Ordering::Equal)
                .then(i.cmp(&j))
        });
        let best = &order[..self.weights.len()];

        let n = self.n;
        let mut y_w = DVector::zeros(n);
        let mut z_w = DVector::zeros(n);
        for (w, &k) in self.weights.iter().zip(best) {
            y_w += *w * &pending.y[k];
            z_w += *w * &pending.z[k];
        }
        // c_m = 1.
        self.mean += self.sigma * &y_w;

        // C^(-1/2) <y>_w = B D^-1 B^T B D <z>_w = B <z>_w: no division by D.
        let cs = self.c_sigma;
        self.p_sigma =
            (1.0 - cs) * &self.p_sigma + (cs * (2.0 - cs) * self.mu_eff).sqrt() * (&self.b * &z_w);
        let ps_norm = self.p_sigma.norm();
        // h_sigma stalls p_c while ||p_sigma|| is large (sigma still rising),
        // so that C does not grow too fast along it.
        let bias = (1.0 - (1.0 - cs).powf(2.0 * (self.generation as f64 + 1.0))).sqrt();
        let h_sigma = ps_norm / bias < (1.4 + 2.0 / (n as f64 + 1.0)) * self.chi_n;
        let cc = self.c_c;
        self.p_c *= 1.0 - cc;
        if h_sigma {
            self.p_c += (cc * (2.0 - cc) * self.mu_eff).sqrt() * &y_w;
        }

        // The weights sum to 1, so the old C keeps 1 - c_1 - c_mu (plus the
        // share p_c lost to the stall).
        let delta = if h_sigma { 0.0 } else { cc * (2.0 - cc) };
        let mut c_new = (1.0 + self.c_1 * delta - self.c_1 - self.c_mu) * &self.c;
        c_new += self.c_1 * &self.p_c * self.p_c.transpose();
        for (w, &k) in self.weights.iter().zip(best) {
            let yk = &pending.y[k];
            c_new += (self.c_mu * w) * yk * yk.transpose();
        }
        self.c = (&c_new + c_new.transpose()) * 0.5;

        self.sigma *= ((cs / self.d_sigma) * (ps_norm / self.chi_n - 1.0)).exp();

        let eig = SymmetricEigen::new(self.c.clone());
        self.b = eig.eigenvectors;
        // Round-off can leave an eigenvalue at or below 0; a tiny floor keeps
        // D real and the sampling defined.
        self.d = eig.eigenvalues.map(|e| e.max(1e-300).sqrt());

        self.pending = None;
        self.generation += 1;
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Runs until the best value is below `target` or `budget` evaluations;
    /// returns the evaluations used and the best point and value.
    fn minimise(
        es: &mut Cmaes,
        f: impl Fn(&[f64]) -> f64,
        target: f64,
        budget: usize,
    ) -> (usize, Vec<f64>, f64) {
        let (mut evals, mut best, mut best_f) = (0, Vec::new(), f64::INFINITY);
        while best_f >= target && evals < budget {
            let xs = es.ask();
            let fs: Vec<f64> = xs.iter().map(|x| f(x)).collect();
            evals += xs.len();
            for (x, &v) in xs.iter().zip(&fs) {
                if v < best_f {
                    (best, best_f) = (x.clone(), v);
                }
            }
            es.tell(&fs).unwrap();
        }
        (evals, best, best_f)
    }

    fn sphere(x: &[f64]) -> f64 {
        x.iter().map(|v| v * v).sum()
    }

    #[test]
    fn mirror_reflects_into_the_unit_interval() {
        for (u, m) in [
            (0.3, 0.3),
            (1.2, 0.8),
            (-0.1, 0.1),
            (2.3, 0.3),
            (1.0, 1.0),
            (-3.0, 1.0),
        ] {
            assert!((mirror(u) - m).abs() < 1e-12, "mirror({u}) = {}", mirror(u));
        }
        let mut rng = Rng::for_run(5, 0);
        for _ in 0..10_000 {
            let u = 50.0 * rng.normal();
            assert!(
                (0.0..=1.0).contains(&mirror(u)),
                "mirror({u}) = {}",
                mirror(u)
            );
            let v = rng.unit();
            assert_eq!(mirror(v).to_bits(), v.to_bits());
        }
        assert_eq!(mirror(1.0), 1.0);
        assert!(mirror(-1e-20) >= 0.0 && mirror(-1e-20) <= 1e-19);
    }

    #[test]
    fn sphere_6d() {
        let mut es = Cmaes::new(&[3.0; 6], 1.0, default_population(6), 1).unwrap();
        let (evals, _, f) = minimise(&mut es, sphere, 1e-10, 3000);
        println!("sphere 6-D: f = {f:e} after {evals} evaluations");
        assert!(f < 1e-10, "f = {f:e} after {evals}");
    }

    #[test]
    fn rotated_ellipsoid_5d() {
        let n = 5;
        let q = DMatrix::from_fn(n, n, |i, j| ((1 + i * n + j) as f64).sin())
            .qr()
            .q();
        let f = |x: &[f64]| {
            let y = &q * DVector::from_column_slice(x);
            (0..n)
                .map(|i| 1e4f64.powf(i as f64 / (n - 1) as f64) * y[i] * y[i])
                .sum::<f64>()
        };
        let mut es = Cmaes::new(&[1.0; 5], 1.0, default_population(n), 2).unwrap();
        let (evals, _, fb) = minimise(&mut es, f, 1e-8, 6000);
        println!("rotated ellipsoid 5-D: f = {fb:e} after {evals} evaluations");
        assert!(fb < 1e-8, "f = {fb:e} after {evals}");
    }

    #[test]
    fn rosenbrock_4d() {
        let f = |x: &[f64]| {
            x.windows(2)
                .map(|w| 100.0 * (w[1] - w[0] * w[0]).powi(2) + (1.0 - w[0]).powi(2))
                .sum::<f64>()
        };
        let mut es = Cmaes::new(&[0.0; 4], 0.5, default_population(4), 3).unwrap();
        let (evals, x, fb) = minimise(&mut es, f, 1e-8, 10_000);
        println!("Rosenbrock 4-D: f = {fb:e} after {evals} evaluations, x = {x:?}");
        assert!(fb < 1e-8, "f = {fb:e} after {evals}");
    }

    #[test]
    fn mirrored_box_finds_an_optimum_on_the_face() {
        let c = [0.2, 0.9, 1.0];
        let f = |x: &[f64]| {
            x.iter()
                .zip(&c)
                .map(|(u, ci)| (mirror(*u) - ci).powi(2))
                .sum::<f64>()
        };
        let mut es = Cmaes::new(&[0.5; 3], 0.3, default_population(3), 4).unwrap();
        let (evals, x, fb) = minimise(&mut es, f, 1e-12, 5000);
        let m: Vec<f64> = x.iter().map(|u| mirror(*u)).collect();
        println!("mirrored box 3-D: f = {fb:e} after {evals} evaluations, mirror(x) = {m:?}");
        for (mi, ci) in m.iter().zip(&c) {
            assert!((mi - ci).abs() < 1e-4, "mirror(x) = {m:?}");
        }
    }

    #[test]
    fn same_inputs_same_points() {
        let run = |seed| {
            let mut es = Cmaes::new(&[1.0, -2.0, 0.5], 0.7, 7, seed).unwrap();
            for _ in 0..20 {
                let xs = es.ask();
                assert_eq!(xs, es.ask(), "a second ask must repeat the draw");
                let fs: Vec<f64> = xs.iter().map(|x| sphere(x)).collect();
                es.tell(&fs).unwrap();
            }
            assert_eq!(es.generation(), 20);
            let bits = |xs: Vec<Vec<f64>>| -> Vec<u64> {
                xs.iter().flatten().map(|v| v.to_bits()).collect()
            };
            bits(es.ask())
        };
        assert_eq!(run(9), run(9));
        assert_ne!(run(9), run(10));
    }

    #[test]
    fn bad_input_is_refused() {
        let msg = |r: Result<Cmaes, String>| r.unwrap_err();
        assert!(msg(Cmaes::new(&[], 1.0, 4, 0)).contains("no coordinates"));
        assert!(msg(Cmaes::new(&[1.0], 0.0, 4, 0)).contains("sigma"));
        assert!(msg(Cmaes::new(&[1.0], -1.0, 4, 0)).contains("sigma"));
        assert!(msg(Cmaes::new(&[1.0], f64::NAN, 4, 0)).contains("sigma"));
        assert!(msg(Cmaes::new(&[1.0], 1.0, 1, 0)).contains("population"));
        assert!(msg(Cmaes::new(&[1.0, f64::NAN], 1.0, 4, 0)).contains("coordinate 1"));

        let mut es = Cmaes::new(&[1.0, 2.0], 1.0, 4, 0).unwrap();
        assert!(es
            .tell(&[1.0; 4])
            .unwrap_err()
            .contains("without a pending ask"));
        es.ask();
        assert!(es.tell(&[1.0; 3]).unwrap_err().contains("told 3 values"));
        assert!(es
            .tell(&[1.0, f64::NAN, 2.0, 3.0])
            .unwrap_err()
            .contains("value 1 is NaN"));
        // The refusals leave the ask pending; +inf ranks last and is taken.
        es.tell(&[1.0, f64::INFINITY, 2.0, 3.0]).unwrap();
        assert_eq!(es.generation(), 1);
        assert!(es.mean().iter().all(|v| v.is_finite()) && es.sigma() > 0.0);
    }
}
