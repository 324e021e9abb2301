//! The machine state that the simulation loop integrates.

/// Joint positions and velocities at time `t`, in SI units, in the linkage's joint order.
#[derive(Debug, Clone, PartialEq)]
pub struct MachineState {
    /// Simulated time, s.
    pub t: f64,
    /// Joint positions (rad or m).
    pub q: Vec<f64>,
    /// Joint velocities (rad/s or m/s).
    pub qd: Vec<f64>,
}

impl MachineState {
    /// A machine at rest at `q`, at time 0.
    pub fn at_rest(q: &[f64]) -> Self {
        MachineState { t: 0.0, q: q.to_vec(), qd: vec![0.0; q.len()] }
    }

    /// Puts the machine at rest at `q`, at time 0, reusing the buffers.
    pub fn reset_to(&mut self, q: &[f64]) {
        self.t = 0.0;
        self.q.clear();
        self.q.extend_from_slice(q);
        self.qd.clear();
        self.qd.resize(q.len(), 0.0);
    }
}
