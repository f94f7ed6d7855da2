//! Index notation's bookkeeping, once for every kind of component: a dense array over a
//! tensor's free indices (each a name and a position, up or down, over the four
//! coordinates), the Einstein convention (a repeated index, once up and once down, is
//! summed; a third appearance, or twice in the same position, is an error), sums that
//! demand the same free indices, and indices moved through a metric. Appendix A's tensors
//! (`tensor`) have a value and a rounding scale per component; tensors on the fields have a
//! `Num` per component, with its derivatives.

use super::EvalError;
use crate::read::Span;

/// An index: its name and whether it is upper.
pub type Index = (String, bool);

/// What a component must do for the index bookkeeping.
pub trait Component: Clone {
    fn zero() -> Self;
    fn add(&self, o: &Self) -> Self;
    fn mul(&self, o: &Self) -> Self;
    fn neg(&self) -> Self;
}

/// A dense tensor over its free indices, row-major in `idx` order (4 values an index).
#[derive(Clone, Debug, PartialEq)]
pub struct Indexed<C> {
    pub idx: Vec<Index>,
    pub c: Vec<C>,
}

pub fn pos_name(i: &Index) -> String {
    format!("{}{}", i.0, if i.1 { "↑" } else { "↓" })
}

/// A tensor's free indices as a set: each name with its position, sorted.
pub fn index_set(idx: &[Index]) -> Vec<String> {
    let mut names: Vec<String> = idx.iter().map(pos_name).collect();
    names.sort();
    names
}

pub fn flatten(at: &[usize]) -> usize {
    at.iter().fold(0, |acc, &d| acc * 4 + d)
}

pub fn unflatten(mut k: usize, at: &mut [usize]) {
    for slot in at.iter_mut().rev() {
        *slot = k % 4;
        k /= 4;
    }
}

fn ill_formed(span: Span, message: String) -> EvalError {
    EvalError::Unsupported { span, message }
}

fn twice_in_one_position(span: Span, name: &str, up: bool) -> EvalError {
    ill_formed(span, format!("the index {name} appears twice as {} index", if up { "an upper" } else { "a lower" }))
}

impl<C: Component> Indexed<C> {
    pub fn scalar(x: C) -> Self {
        Indexed { idx: Vec::new(), c: vec![x] }
    }

    pub fn from_fn(idx: Vec<Index>, f: impl Fn(&[usize]) -> C) -> Self {
        let n = 4usize.pow(idx.len() as u32);
        let mut at = vec![0usize; idx.len()];
        let c = (0..n)
            .map(|k| {
                unflatten(k, &mut at);
                f(&at)
            })
            .collect();
        Indexed { idx, c }
    }

    pub fn rank(&self) -> usize {
        self.idx.len()
    }

    pub fn get(&self, at: &[usize]) -> &C {
        &self.c[flatten(at)]
    }

    pub fn map(&self, f: impl Fn(&C) -> C) -> Self {
        Indexed { idx: self.idx.clone(), c: self.c.iter().map(f).collect() }
    }

    /// The same tensor with its indices in the order of `order` (same names and positions).
    pub fn permuted(&self, order: &[Index]) -> Self {
        if order == self.idx.as_slice() {
            return self.clone();
        }
        let r = self.rank();
        let stride = |k: usize| 4usize.pow((r - 1 - k) as u32);
        // Output slot k reads source slot perm[k].
        let perm: Vec<usize> =
            order.iter().map(|i| self.idx.iter().position(|j| j == i).expect("same indices")).collect();
        let mut at = vec![0usize; r];
        let c = (0..self.c.len())
            .map(|k| {
                unflatten(k, &mut at);
                let src: usize = perm.iter().enumerate().map(|(slot, &p)| at[slot] * stride(p)).sum();
                self.c[src].clone()
            })
            .collect();
        Indexed { idx: order.to_vec(), c }
    }

    pub fn negated(&self) -> Self {
        self.map(C::neg)
    }

    /// Sums over each index that appears once up and once down.
    pub fn traced(self, span: Span) -> Result<Self, EvalError> {
        let mut pairs: Vec<(usize, usize)> = Vec::new();
        for a in 0..self.idx.len() {
            for b in a + 1..self.idx.len() {
                if self.idx[a].0 == self.idx[b].0 {
                    if self.idx[a].1 == self.idx[b].1 {
                        return Err(twice_in_one_position(span, &self.idx[a].0, self.idx[a].1));
                    }
                    pairs.push((a, b));
                }
            }
        }
        let used: Vec<usize> = pairs.iter().flat_map(|&(a, b)| [a, b]).collect();
        if used.len() != used.iter().collect::<std::collections::BTreeSet<_>>().len() {
            return Err(ill_formed(span, "an index appears more than twice".into()));
        }
        if pairs.is_empty() {
            return Ok(self);
        }
        let free: Vec<usize> = (0..self.idx.len()).filter(|k| !used.contains(k)).collect();
        let idx = free.iter().map(|&k| self.idx[k].clone()).collect();
        let c = pairs.len();
        Ok(Indexed::from_fn(idx, |at| {
            let mut acc = C::zero();
            let mut full = vec![0; self.idx.len()];
            for (k, &f) in free.iter().enumerate() {
                full[f] = at[k];
            }
            let mut digits = vec![0; c];
            for m in 0..4usize.pow(c as u32) {
                unflatten(m, &mut digits);
                for (p, &(a, b)) in pairs.iter().enumerate() {
                    full[a] = digits[p];
                    full[b] = digits[p];
                }
                acc = acc.add(self.get(&full));
            }
            acc
        }))
    }

    /// The product, contracted over each index the factors share once up and once down
    /// (summed directly, without forming the outer product).
    pub fn times(&self, o: &Self, span: Span) -> Result<Self, EvalError> {
        let mut pairs: Vec<(usize, usize)> = Vec::new();
        for (a, ia) in self.idx.iter().enumerate() {
            for (b, ib) in o.idx.iter().enumerate() {
                if ia.0 == ib.0 {
                    if ia.1 == ib.1 {
                        return Err(twice_in_one_position(span, &ia.0, ia.1));
                    }
                    // Each is paired once: a tensor's free indices are distinct (`traced`), and a
                    // product refuses a third appearance before it multiplies.
                    pairs.push((a, b));
                }
            }
        }
        let free_a: Vec<usize> = (0..self.rank()).filter(|k| !pairs.iter().any(|p| p.0 == *k)).collect();
        let free_b: Vec<usize> = (0..o.rank()).filter(|k| !pairs.iter().any(|p| p.1 == *k)).collect();
        let idx: Vec<Index> =
            free_a.iter().map(|&k| self.idx[k].clone()).chain(free_b.iter().map(|&k| o.idx[k].clone())).collect();
        // Offsets by strides: the free part of each factor's offset, then a table of the
        // contracted parts, so the inner sum is two lookups per term.
        let stride = |rank: usize, k: usize| 4usize.pow((rank - 1 - k) as u32);
        let c = pairs.len();
        let mut digits = vec![0usize; c];
        let (contr_a, contr_b): (Vec<usize>, Vec<usize>) = (0..4usize.pow(c as u32))
            .map(|m| {
                unflatten(m, &mut digits);
                pairs
                    .iter()
                    .zip(&digits)
                    .fold((0, 0), |(x, y), (&(a, b), &d)| (x + d * stride(self.rank(), a), y + d * stride(o.rank(), b)))
            })
            .unzip();
        let n = 4usize.pow(idx.len() as u32);
        let mut out = Vec::with_capacity(n);
        let mut at = vec![0usize; idx.len()];
        for k in 0..n {
            unflatten(k, &mut at);
            let base_a: usize = free_a.iter().enumerate().map(|(j, &f)| at[j] * stride(self.rank(), f)).sum();
            let base_b: usize =
                free_b.iter().enumerate().map(|(j, &f)| at[free_a.len() + j] * stride(o.rank(), f)).sum();
            let mut acc = C::zero();
            for (ca, cb) in contr_a.iter().zip(&contr_b) {
                acc = acc.add(&self.c[base_a + ca].mul(&o.c[base_b + cb]));
            }
            out.push(acc);
        }
        Ok(Indexed { idx, c: out })
    }

    /// Every factor's product, with Einstein's convention: an index appears at most twice in
    /// one product (contracting pairwise alone would sum the first two and leave the third
    /// free). `spans`: each factor's, to name the one with the third appearance.
    pub fn product(factors: Vec<Self>, spans: &[Span], span: Span) -> Result<Self, EvalError> {
        let mut seen: Vec<&str> = Vec::new();
        for (t, s) in factors.iter().zip(spans) {
            seen.extend(t.idx.iter().map(|i| i.0.as_str()));
            if let Some(name) = t.idx.iter().find(|i| seen.iter().filter(|n| **n == i.0).count() > 2) {
                return Err(ill_formed(*s, format!("the index {} appears more than twice", name.0)));
            }
        }
        let mut it = factors.into_iter();
        let mut acc = it.next().expect("a product has a factor");
        for t in it {
            acc = acc.times(&t, span)?;
        }
        Ok(acc)
    }

    /// self ± o, which must have the same free indices (in any order).
    pub fn plus(&self, o: &Self, negate: bool, span: Span) -> Result<Self, EvalError> {
        let (a_names, b_names) = (index_set(&self.idx), index_set(&o.idx));
        if a_names != b_names {
            // Terms (and sides) of index notation carry the same free indices: no reading else.
            return Err(ill_formed(
                span,
                format!(
                    "ill-formed index notation: the terms' free indices differ: {{{}}} in the first, {{{}}} in the second",
                    a_names.join(" "),
                    b_names.join(" ")
                ),
            ));
        }
        let b = o.permuted(&self.idx);
        let c = self.c.iter().zip(&b.c).map(|(x, y)| if negate { x.add(&y.neg()) } else { x.add(y) }).collect();
        Ok(Indexed { idx: self.idx.clone(), c })
    }

    /// Slot `k` raised (to upper) or lowered through `m`, the metric (g^{μν} to raise, g_{μν}
    /// to lower) as a 4×4 array of components.
    pub fn moved(&self, k: usize, to_upper: bool, m: &[[C; 4]; 4]) -> Self {
        let mut idx = self.idx.clone();
        idx[k].1 = to_upper;
        let stride = 4usize.pow((self.rank() - 1 - k) as u32);
        let c = (0..self.c.len())
            .map(|off| {
                let d = (off / stride) % 4;
                let base = off - d * stride;
                (0..4).fold(C::zero(), |acc, j| acc.add(&m[d][j].mul(&self.c[base + j * stride])))
            })
            .collect();
        Indexed { idx, c }
    }

    /// The indices renamed to `names` (same count), with each moved to the position `names`
    /// gives it through the metric; a name repeated among them is a trace.
    pub fn as_used(
        &self,
        names: &[Index],
        up: &[[C; 4]; 4],
        down: &[[C; 4]; 4],
        span: Span,
    ) -> Result<Self, EvalError> {
        let mut t = self.clone();
        for (k, (_, want_up)) in names.iter().enumerate() {
            if t.idx[k].1 != *want_up {
                t = t.moved(k, *want_up, if *want_up { up } else { down });
            }
        }
        t.idx = names.to_vec();
        t.traced(span)
    }
}
