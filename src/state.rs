//! Grid state: velocities at vertices, thermodynamic and magnetic quantities at cell centres.

/// Which parts of the magnetic field a scene carries (SPEC 1: no field code runs where a scene
/// sets none, and a field with only B_z needs no projection).
#[derive(Clone, Copy, Debug, PartialEq, Eq, serde::Serialize)]
#[serde(rename_all = "snake_case")]
pub enum FieldKind {
    None,
    /// Only the out-of-plane component B_z.
    OutOfPlane,
    /// In-plane field (projected to be solenoidal), with or without B_z.
    InPlane,
}

impl FieldKind {
    pub fn any(self) -> bool {
        self != FieldKind::None
    }
    pub fn in_plane(self) -> bool {
        self == FieldKind::InPlane
    }
}

/// Three components stored as separate arrays.
#[derive(Clone, Debug, Default, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Vec3Field {
    pub x: Vec<f64>,
    pub y: Vec<f64>,
    pub z: Vec<f64>,
}

impl Vec3Field {
    pub fn zeros(n: usize) -> Self {
        Vec3Field { x: vec![0.0; n], y: vec![0.0; n], z: vec![0.0; n] }
    }
    #[inline]
    pub fn get(&self, k: usize) -> [f64; 3] {
        [self.x[k], self.y[k], self.z[k]]
    }
    #[inline]
    pub fn set(&mut self, k: usize, v: [f64; 3]) {
        self.x[k] = v[0];
        self.y[k] = v[1];
        self.z[k] = v[2];
    }
    pub fn copy_from(&mut self, o: &Vec3Field) {
        self.x.copy_from_slice(&o.x);
        self.y.copy_from_slice(&o.y);
        self.z.copy_from_slice(&o.z);
    }
    pub fn fill(&mut self, v: f64) {
        self.x.fill(v);
        self.y.fill(v);
        self.z.fill(v);
    }
    pub fn len(&self) -> usize {
        self.x.len()
    }
    pub fn is_empty(&self) -> bool {
        self.x.is_empty()
    }
}

/// The grid solution at one time level on one mesh.
#[derive(Clone, Debug, Default, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct GridState {
    /// Vertex mass.
    pub vmass: Vec<f64>,
    /// Vertex velocity.
    pub u: Vec3Field,
    /// Cell mass.
    pub cmass: Vec<f64>,
    /// Cell specific internal energy I.
    pub eint: Vec<f64>,
    /// Cell magnetic field B (cell average).
    pub b: Vec3Field,
    /// Cell magnetization M; M - B = grad(phi) (Eq. 11).
    pub m: Vec3Field,
}

impl GridState {
    pub fn new(ncells: usize, nvertices: usize) -> GridState {
        GridState {
            vmass: vec![0.0; nvertices],
            u: Vec3Field::zeros(nvertices),
            cmass: vec![0.0; ncells],
            eint: vec![0.0; ncells],
            b: Vec3Field::zeros(ncells),
            m: Vec3Field::zeros(ncells),
        }
    }

    /// Whether every array has the length of a grid of `ncells` cells and `nvertices`
    /// vertices (a state read back from a checkpoint).
    pub fn fits(&self, ncells: usize, nvertices: usize) -> bool {
        let field = |f: &Vec3Field, n: usize| f.x.len() == n && f.y.len() == n && f.z.len() == n;
        self.vmass.len() == nvertices
            && field(&self.u, nvertices)
            && self.cmass.len() == ncells
            && self.eint.len() == ncells
            && field(&self.b, ncells)
            && field(&self.m, ncells)
    }

    pub fn copy_from(&mut self, o: &GridState) {
        self.vmass.copy_from_slice(&o.vmass);
        self.u.copy_from(&o.u);
        self.cmass.copy_from_slice(&o.cmass);
        self.eint.copy_from_slice(&o.eint);
        self.b.copy_from(&o.b);
        self.m.copy_from(&o.m);
    }
}
