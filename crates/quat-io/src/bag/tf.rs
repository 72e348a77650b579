//! The tf tree of a bag and the lookup of one transform through it.
//!
//! Every transform on `/tf` or `/tf_static` is an edge `T_parent_child` (the pose of the child
//! in the parent: it maps child coordinates to parent ones, the body -> world rotation of the
//! child). A frame has one parent. `lookup(P, C)` finds the lowest common ancestor L and returns
//! `T_P_C = T_L_P^-1 T_L_C`, each `T_L_X` the product of the edges from L down to X.
//!
//! Time: static edges (only ever on `/tf_static`) are constant (their last value). The result
//! is given at the stamps of the chain's dynamic edges, restricted to the span where all of them
//! are known; an edge without a sample at a stamp is interpolated there (slerp for the rotation,
//! linear for the translation), so where one dynamic edge is in the chain its samples are used
//! exactly. A chain of static edges only gives one row, at the latest static stamp.
//!
//! Error: each product and inverse is within a few eps (quat-core's `Rigid`); the interpolation
//! is quat-core's slerp.

use super::decode::Transform;
use quat_core::{Quat, Rigid};
use std::collections::{BTreeSet, HashMap};

/// One edge: its parent and its samples, in time order.
struct Edge {
    parent: String,
    dynamic: bool,
    t: Vec<i64>,
    q: Vec<[f64; 4]>,
    p: Vec<[f64; 3]>,
}

impl Edge {
    fn at(&self, t: i64) -> Rigid<f64> {
        let k = if self.dynamic {
            self.t.partition_point(|&s| s < t)
        } else {
            self.t.len() - 1
        };
        let rigid = |k: usize| Rigid::new(Quat::from_wxyz(self.q[k]), self.p[k]);
        if k == self.t.len() {
            return rigid(k - 1);
        }
        if !self.dynamic || self.t[k] == t || k == 0 {
            return rigid(k);
        }
        let (a, b) = (rigid(k - 1), rigid(k));
        let f = (t - self.t[k - 1]) as f64 / (self.t[k] - self.t[k - 1]) as f64;
        let d = |i: usize| a.translation[i] + (b.translation[i] - a.translation[i]) * f;
        Rigid::new(a.rotation.slerp(b.rotation, f), [d(0), d(1), d(2)])
    }
}

/// The transforms of a bag, by child frame.
#[derive(Default)]
pub struct Tree {
    edges: HashMap<String, Edge>,
}

/// The rows of a lookup: stamps, `[w, x, y, z]`, translations.
pub type Rows = (Vec<i64>, Vec<[f64; 4]>, Vec<[f64; 3]>);

impl Tree {
    /// Adds a transform seen at time `t` (its header stamp or the bag time), from `/tf_static`
    /// when `is_static`.
    pub fn add(&mut self, tr: Transform, t: i64, is_static: bool) -> Result<(), String> {
        let e = self.edges.entry(tr.child.clone()).or_insert_with(|| Edge {
            parent: tr.parent.clone(),
            dynamic: false,
            t: Vec::new(),
            q: Vec::new(),
            p: Vec::new(),
        });
        if e.parent != tr.parent {
            return Err(format!(
                "frame {:?} has two parents in the tf tree, {:?} and {:?}",
                tr.child, e.parent, tr.parent
            ));
        }
        e.dynamic |= !is_static;
        e.t.push(t);
        e.q.push(tr.sample.q);
        e.p.push(tr.sample.p.unwrap_or([0.0; 3]));
        Ok(())
    }

    fn frames(&self) -> String {
        let mut f: BTreeSet<&str> = self.edges.keys().map(String::as_str).collect();
        f.extend(self.edges.values().map(|e| e.parent.as_str()));
        f.into_iter().collect::<Vec<_>>().join(", ")
    }

    /// `[frame, parent, grandparent, ..., root]`.
    fn ancestors<'a>(&'a self, mut frame: &'a str) -> Result<Vec<&'a str>, String> {
        let mut out = vec![frame];
        while let Some(e) = self.edges.get(frame) {
            frame = &e.parent;
            if out.contains(&frame) {
                return Err(format!("the tf tree has a cycle through {frame:?}"));
            }
            out.push(frame);
        }
        Ok(out)
    }

    /// `T_parent_child` through the tree, at the stamps of the chain's dynamic edges.
    pub fn lookup(mut self, parent: &str, child: &str) -> Result<Rows, String> {
        for e in self.edges.values_mut() {
            // Stable: samples with equal stamps keep their bag order.
            let mut idx: Vec<usize> = (0..e.t.len()).collect();
            idx.sort_by_key(|&k| e.t[k]);
            e.t = idx.iter().map(|&k| e.t[k]).collect();
            e.q = idx.iter().map(|&k| e.q[k]).collect();
            e.p = idx.iter().map(|&k| e.p[k]).collect();
        }
        let known =
            |f: &str| self.edges.contains_key(f) || self.edges.values().any(|e| e.parent == f);
        for f in [parent, child] {
            if !known(f) {
                return Err(format!(
                    "frame {f:?} is not in the tf tree; frames: {}",
                    self.frames()
                ));
            }
        }
        let up_c = self.ancestors(child)?;
        let up_p = self.ancestors(parent)?;
        let lca = up_c.iter().position(|f| up_p.contains(f)).ok_or_else(|| {
            format!("frames {parent:?} and {child:?} are not connected in the tf tree")
        })?;
        let lca_p = up_p.iter().position(|f| *f == up_c[lca]).expect("common");
        let chain_c: Vec<&Edge> = up_c[..lca].iter().map(|f| &self.edges[*f]).collect();
        let chain_p: Vec<&Edge> = up_p[..lca_p].iter().map(|f| &self.edges[*f]).collect();
        let all = || chain_c.iter().chain(&chain_p);
        let dynamic: Vec<&&Edge> = all().filter(|e| e.dynamic).collect();
        let stamps: Vec<i64> = if dynamic.is_empty() {
            all()
                .filter_map(|e| e.t.last().copied())
                .max()
                .into_iter()
                .collect()
        } else {
            let lo = dynamic.iter().map(|e| e.t[0]).max().expect("non-empty");
            let hi = dynamic
                .iter()
                .map(|e| *e.t.last().expect("a sample"))
                .min()
                .expect("non-empty");
            let set: BTreeSet<i64> = dynamic
                .iter()
                .flat_map(|e| e.t.iter().copied())
                .filter(|&t| lo <= t && t <= hi)
                .collect();
            set.into_iter().collect()
        };
        let down = |chain: &[&Edge], t: i64| {
            chain
                .iter()
                .rev()
                .fold(Rigid::<f64>::identity(), |acc, e| acc * e.at(t))
        };
        let n = stamps.len();
        let (mut q, mut p) = (Vec::with_capacity(n), Vec::with_capacity(n));
        for &t in &stamps {
            let r = down(&chain_p, t).inverse() * down(&chain_c, t);
            let o = r.rotation;
            q.push([o.w, o.x, o.y, o.z]);
            p.push(r.translation);
        }
        Ok((stamps, q, p))
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::bag::decode::Sample;

    fn tr(parent: &str, child: &str, t: i64, q: Quat<f64>, p: [f64; 3]) -> Transform {
        Transform {
            parent: parent.into(),
            child: child.into(),
            sample: Sample {
                stamp: t,
                q: [q.w, q.x, q.y, q.z],
                p: Some(p),
            },
        }
    }

    #[test]
    fn chain_static_dynamic_and_interpolation() {
        let z = |a: f64| Quat::from_axis_angle([0.0, 0.0, 1.0], a);
        let mut tree = Tree::default();
        tree.add(tr("map", "odom", 0, z(0.0), [1.0, 0.0, 0.0]), 0, false)
            .unwrap();
        tree.add(tr("map", "odom", 100, z(1.0), [3.0, 0.0, 0.0]), 100, false)
            .unwrap();
        let cam = Rigid::new(z(0.5), [0.0, 1.0, 0.0]);
        tree.add(tr("odom", "cam", 7, cam.rotation, cam.translation), 7, true)
            .unwrap();
        let (t, q, p) = tree.lookup("map", "cam").unwrap();
        assert_eq!(t, vec![0, 100]);
        let want = Rigid::new(z(1.0), [3.0, 0.0, 0.0]) * cam;
        let got = Quat::from_wxyz(q[1]);
        assert!(got.angle_between(want.rotation) < 1e-15);
        assert!((p[1][0] - want.translation[0]).abs() < 1e-15);
        // Interpolated: a second dynamic edge with a sample at t = 50.
        let mut tree = Tree::default();
        for (t, a) in [(0, 0.0), (100, 1.0)] {
            tree.add(tr("map", "odom", t, z(a), [0.0; 3]), t, false)
                .unwrap();
        }
        for t in [0, 50, 100] {
            tree.add(tr("odom", "base", t, z(0.0), [0.0; 3]), t, false)
                .unwrap();
        }
        let (t, q, _) = tree.lookup("map", "base").unwrap();
        assert_eq!(t, vec![0, 50, 100]);
        assert!(Quat::from_wxyz(q[1]).angle_between(z(0.5)) < 1e-15);
        let e = tree_with_two_parents();
        assert!(e.contains("two parents"), "{e}");
    }

    fn tree_with_two_parents() -> String {
        let mut tree = Tree::default();
        tree.add(tr("a", "c", 0, Quat::IDENTITY, [0.0; 3]), 0, false)
            .unwrap();
        tree.add(tr("b", "c", 0, Quat::IDENTITY, [0.0; 3]), 0, false)
            .unwrap_err()
    }
}
