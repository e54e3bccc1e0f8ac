//! The study's random numbers: xoshiro256** seeded through SplitMix64, one
//! generator per run from (seed, run index), so that a run's draws do not
//! depend on which thread or worker runs it, nor in which order.

use super::Dist;

/// xoshiro256** (Blackman and Vigna), seeded with SplitMix64.
#[derive(Debug, Clone)]
pub struct Rng {
    s: [u64; 4],
}

fn splitmix64(x: &mut u64) -> u64 {
    *x = x.wrapping_add(0x9E37_79B9_7F4A_7C15);
    let mut z = *x;
    z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
    z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
    z ^ (z >> 31)
}

impl Rng {
    /// The generator of run `run` of a study seeded with `seed`.
    pub fn for_run(seed: u64, run: u64) -> Self {
        let mut sm = seed;
        let a = splitmix64(&mut sm);
        let mut x = a ^ run.wrapping_mul(0xD1B5_4A32_D192_ED03);
        // Mix once more so that neighbouring runs start far apart.
        let mut s = [0; 4];
        for v in s.iter_mut() {
            *v = splitmix64(&mut x);
        }
        Self { s }
    }

    pub fn next_u64(&mut self) -> u64 {
        let result = self.s[1].wrapping_mul(5).rotate_left(7).wrapping_mul(9);
        let t = self.s[1] << 17;
        self.s[2] ^= self.s[0];
        self.s[3] ^= self.s[1];
        self.s[1] ^= self.s[2];
        self.s[0] ^= self.s[3];
        self.s[2] ^= t;
        self.s[3] = self.s[3].rotate_left(45);
        result
    }

    /// Uniform on [0, 1), 53 bits.
    pub fn unit(&mut self) -> f64 {
        (self.next_u64() >> 11) as f64 * (1.0 / (1u64 << 53) as f64)
    }

    /// A standard normal (Box-Muller; two uniforms per draw).
    pub fn normal(&mut self) -> f64 {
        let u1 = 1.0 - self.unit(); // (0, 1]
        let u2 = self.unit();
        (-2.0 * u1.ln()).sqrt() * (std::f64::consts::TAU * u2).cos()
    }

    /// One draw of `d`.
    pub fn draw(&mut self, d: Dist) -> f64 {
        match d {
            Dist::Uniform(lo, hi) => lo + (hi - lo) * self.unit(),
            Dist::Normal(m, sd) => m + sd * self.normal(),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn draws_depend_on_seed_and_run_only() {
        let a: Vec<u64> = (0..4).map(|_| Rng::for_run(1, 7).next_u64()).collect();
        assert!(a.windows(2).all(|w| w[0] == w[1]));
        assert_ne!(Rng::for_run(1, 7).next_u64(), Rng::for_run(1, 8).next_u64());
        assert_ne!(Rng::for_run(1, 7).next_u64(), Rng::for_run(2, 7).next_u64());
    }

    #[test]
    fn uniform_and_normal_have_their_moments() {
        let n = 20_000;
        let mut u = Vec::with_capacity(n);
        let mut z = Vec::with_capacity(n);
        for r in 0..n as u64 {
            let mut g = Rng::for_run(3, r);
            u.push(g.draw(Dist::Uniform(1.6, 2.4)));
            z.push(g.draw(Dist::Normal(2.03, 0.1)));
        }
        let mean = |v: &[f64]| v.iter().sum::<f64>() / v.len() as f64;
        let var = |v: &[f64]| {
            let m = mean(v);
            v.iter().map(|x| (x - m).powi(2)).sum::<f64>() / v.len() as f64
        };
        assert!(u.iter().all(|&x| (1.6..2.4).contains(&x)));
        // Uniform: mean 2.0, variance 0.8^2 / 12; normal: 2.03, 0.01.
        assert!((mean(&u) - 2.0).abs() < 0.01, "{}", mean(&u));
        assert!((var(&u) / (0.64 / 12.0) - 1.0).abs() < 0.05, "{}", var(&u));
        assert!((mean(&z) - 2.03).abs() < 0.003, "{}", mean(&z));
        assert!((var(&z) / 0.01 - 1.0).abs() < 0.05, "{}", var(&z));
    }
}
