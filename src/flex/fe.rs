//! The beam finite-element model of one flexible body: nodes along a polyline in the body frame, one
//! section per element, the assembled stiffness K and consistent mass M (the matrices the paper's
//! Eqs. (2)-(3) transform), the skew mass M_S, boundary conditions and consistent load vectors.
//!
//! DOF numbering: node `n` owns DOFs `3n` (x displacement, m), `3n+1` (y displacement, m) and `3n+2`
//! (small rotation, rad), all in the body frame.

use super::FlexError;
use super::element::{self, Mat6, Section, Vec6};
use crate::math::{DMat, Vec2};

/// One beam element between two nodes.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct BeamElement {
    /// Start and end node indices.
    pub nodes: [usize; 2],
    /// Section and material.
    pub section: Section,
}

/// A planar frame of Euler-Bernoulli beam elements.
#[derive(Debug, Clone, PartialEq)]
pub struct BeamModel {
    /// Undeformed node positions in the body frame, m.
    pub nodes: Vec<Vec2>,
    /// The elements.
    pub elements: Vec<BeamElement>,
}

impl BeamModel {
    /// A straight uniform beam from (0, 0) to (`length`, 0) m with `n_elements` equal elements.
    ///
    /// # Errors
    /// [`FlexError::InvalidSpec`] for a non-positive length, zero elements or an invalid section.
    pub fn straight(length: f64, n_elements: usize, section: Section) -> Result<Self, FlexError> {
        Self::polyline(
            &[Vec2::zeros(), Vec2::new(length, 0.0)],
            n_elements,
            &[section],
        )
    }

    /// Nodes along the polyline `vertices` (body frame, m), each segment cut into `subdivide` equal
    /// elements; `sections` has one entry for all segments or one per segment. Vertex `i` becomes FE
    /// node `i * subdivide`.
    ///
    /// # Errors
    /// [`FlexError::InvalidSpec`] for fewer than two vertices, a zero-length segment, `subdivide == 0`,
    /// a wrong number of sections or an invalid section.
    pub fn polyline(
        vertices: &[Vec2],
        subdivide: usize,
        sections: &[Section],
    ) -> Result<Self, FlexError> {
        let segs = vertices.len().saturating_sub(1);
        if segs == 0 || subdivide == 0 {
            return Err(FlexError::spec(
                "",
                "need at least two nodes and one element per segment",
            ));
        }
        if sections.len() != 1 && sections.len() != segs {
            return Err(FlexError::spec(
                "",
                format!("{} sections for {segs} segments", sections.len()),
            ));
        }
        if let Some(bad) = sections.iter().position(|s| !s.is_valid()) {
            return Err(FlexError::spec(
                "",
                format!("section {bad} must have positive E, rho, A, I"),
            ));
        }
        let mut nodes = vec![vertices[0]];
        let mut elements = Vec::with_capacity(segs * subdivide);
        for (k, w) in vertices.windows(2).enumerate() {
            if (w[1] - w[0]).norm() <= 0.0 || !(w[1] - w[0]).norm().is_finite() {
                return Err(FlexError::spec("", format!("segment {k} has zero length")));
            }
            let section = sections[if sections.len() == 1 { 0 } else { k }];
            for j in 1..=subdivide {
                let t = j as f64 / subdivide as f64;
                nodes.push(w[0] + (w[1] - w[0]) * t);
                let n = nodes.len() - 1;
                elements.push(BeamElement {
                    nodes: [n - 1, n],
                    section,
                });
            }
        }
        Ok(BeamModel { nodes, elements })
    }

    /// Number of DOFs, 3 per node.
    #[must_use]
    pub fn dof_count(&self) -> usize {
        3 * self.nodes.len()
    }

    /// The three DOF indices (x, y, rotation) of `node`.
    #[must_use]
    pub fn node_dofs(node: usize) -> [usize; 3] {
        [3 * node, 3 * node + 1, 3 * node + 2]
    }

    /// Length h (m) and unit direction of element `e`.
    #[must_use]
    pub fn element_geometry(&self, e: usize) -> (f64, Vec2) {
        let [a, b] = self.elements[e].nodes;
        let d = self.nodes[b] - self.nodes[a];
        let h = d.norm();
        (h, d / h)
    }

    /// Total mass sum(rho A h), kg.
    #[must_use]
    pub fn total_mass(&self) -> f64 {
        (0..self.elements.len())
            .map(|e| self.elements[e].section.mass_per_length() * self.element_geometry(e).0)
            .sum()
    }

    fn element_dofs(&self, e: usize) -> [usize; 6] {
        let [a, b] = self.elements[e].nodes;
        [3 * a, 3 * a + 1, 3 * a + 2, 3 * b, 3 * b + 1, 3 * b + 2]
    }

    /// Assembles `T^T f(e) T` over the elements into a dense matrix.
    fn assemble(&self, local: impl Fn(usize, &Section, f64) -> Mat6) -> DMat {
        let n = self.dof_count();
        let mut out = DMat::zeros(n, n);
        for e in 0..self.elements.len() {
            let (h, dir) = self.element_geometry(e);
            let t = element::local_from_body(dir);
            let ke = t.transpose() * local(e, &self.elements[e].section, h) * t;
            let dofs = self.element_dofs(e);
            for (r, &i) in dofs.iter().enumerate() {
                for (c, &j) in dofs.iter().enumerate() {
                    out[(i, j)] += ke[(r, c)];
                }
            }
        }
        out
    }

    /// Assembles element load vectors `T^T f(e)` into a body-frame nodal load vector.
    fn assemble_load(&self, local: impl Fn(usize, f64, Vec2) -> Vec6) -> Vec<f64> {
        let mut out = vec![0.0; self.dof_count()];
        for e in 0..self.elements.len() {
            let (h, dir) = self.element_geometry(e);
            let fe = element::local_from_body(dir).transpose() * local(e, h, dir);
            for (r, &i) in self.element_dofs(e).iter().enumerate() {
                out[i] += fe[r];
            }
        }
        out
    }

    /// Assembled stiffness K, N/m (translation), N/rad, N.m/rad (rotation).
    #[must_use]
    pub fn stiffness(&self) -> DMat {
        self.assemble(|_, s, h| element::local_stiffness(s, h))
    }

    /// Assembled consistent mass M, kg (translation), kg.m, kg.m^2.
    #[must_use]
    pub fn mass(&self) -> DMat {
        self.assemble(|_, s, h| element::local_mass(s, h))
    }

    /// Assembled skew mass M_S = ∫ rho A N^T S N ds, kg (skew-symmetric; the Coriolis invariant is
    /// Phi^T M_S Phi).
    #[must_use]
    pub fn skew_mass(&self) -> DMat {
        self.assemble(|_, s, h| element::local_skew_mass(s, h))
    }

    /// Assembled geometric stiffness for the axial force `axial(e, xi)` (N, tension positive) in
    /// element `e` at `xi = s/h`, N/m.
    #[must_use]
    pub fn geometric_stiffness(&self, axial: impl Fn(usize, f64) -> f64) -> DMat {
        self.assemble(|e, _, h| element::local_geometric_stiffness(h, |xi| axial(e, xi)))
    }

    /// Consistent nodal load vector (body frame, N and N.m) of a distributed load on elements
    /// `elements` given per unit length in the body frame by `w(e, xi)`, N/m.
    #[must_use]
    pub fn distributed_load(
        &self,
        elements: std::ops::Range<usize>,
        w: impl Fn(usize, f64) -> Vec2,
    ) -> Vec<f64> {
        self.assemble_load(|e, h, dir| {
            if !elements.contains(&e) {
                return Vec6::zeros();
            }
            element::local_load(h, |xi| {
                let wb = w(e, xi);
                Vec2::new(dir.dot(&wb), dir.x * wb.y - dir.y * wb.x)
            })
        })
    }

    /// Nodal load vector of a uniform thermal curvature `kappa` (1/m, positive bends each element
    /// towards the left of its axis) on every element: the bimetal load, N.m.
    #[must_use]
    pub fn thermal_curvature_load(&self, kappa: f64) -> Vec<f64> {
        self.assemble_load(|e, _, _| element::local_thermal_load(&self.elements[e].section, kappa))
    }

    /// Nodal load vector of a point force `force` (N, body frame) and moment `moment` (N.m) at `node`.
    #[must_use]
    pub fn point_load(&self, node: usize, force: Vec2, moment: f64) -> Vec<f64> {
        let mut f = vec![0.0; self.dof_count()];
        let [i, j, k] = Self::node_dofs(node);
        f[i] = force.x;
        f[j] = force.y;
        f[k] = moment;
        f
    }

    /// Body-frame axial distributed load (N/m) along element `e` at `xi` of a distributed load `w`
    /// (N/m, body frame).
    pub(crate) fn axial_component(&self, e: usize, w: Vec2) -> f64 {
        self.element_geometry(e).1.dot(&w)
    }

    /// Undeformed position of element `e` at `xi`, body frame, m.
    pub(crate) fn point_on(&self, e: usize, xi: f64) -> Vec2 {
        let [a, b] = self.elements[e].nodes;
        self.nodes[a] * (1.0 - xi) + self.nodes[b] * xi
    }

    /// Local axial end forces of element `e` for body-frame nodal displacements `u` and the element's
    /// own consistent load `f_local`: returns the tension N1 at the start node, N.
    pub(crate) fn start_tension(&self, e: usize, u: &[f64], f_local: &Vec6) -> f64 {
        let (h, dir) = self.element_geometry(e);
        let t = element::local_from_body(dir);
        let ug = Vec6::from_iterator(self.element_dofs(e).iter().map(|&i| u[i]));
        let ul = t * ug;
        let ea = self.elements[e].section.axial_stiffness() / h;
        ea * (ul[3] - ul[0]) + f_local[0]
    }

    /// Validates node indices against this model.
    ///
    /// # Errors
    /// [`FlexError::InvalidSpec`] naming the first index out of range.
    pub fn check_nodes(&self, body: &str, nodes: &[usize]) -> Result<(), FlexError> {
        match nodes.iter().find(|&&n| n >= self.nodes.len()) {
            Some(n) => Err(FlexError::spec(
                body,
                format!("node {n} out of range (model has {})", self.nodes.len()),
            )),
            None => Ok(()),
        }
    }
}

/// DOFs of all the given nodes, in node order.
#[must_use]
pub fn dofs_of_nodes(nodes: &[usize]) -> Vec<usize> {
    nodes
        .iter()
        .flat_map(|&n| BeamModel::node_dofs(n))
        .collect()
}
