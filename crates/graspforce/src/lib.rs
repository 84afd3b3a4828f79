//! graspforce: optimal contact forces for multifingered grasps.

pub mod baseline;
pub mod certificate;
pub mod cone;
pub mod csr;
pub mod error;
pub mod grasp;
pub mod linalg;
pub mod online;
pub mod polytope;
pub mod size;
pub mod solution;
pub mod table;
pub mod table_file;
pub mod timing;
pub mod trajectory;
pub mod vertex_blocks;

pub use certificate::Certificate;
pub use error::{Error, Result};
pub use grasp::{Contact, ContactSpec, Grasp, GraspSpec, PrimitiveWrenches};
pub use linalg::Vec6;
pub use online::Solver;
pub use solution::{ContactForce, Method, MethodKind, Solution};
pub use table::{BuildOptions, ForceTable};
pub use trajectory::WrenchSample;
