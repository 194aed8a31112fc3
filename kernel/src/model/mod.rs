//! The grasping system's model (chapter sections 28.2 and 28.3): contact
//! frames, contact models, joints, the grasp, and the selected G and J.

pub mod contact;
pub mod frame;
pub mod grasp;
pub mod hand;
pub mod system;
