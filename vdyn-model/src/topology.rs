//! The joints must make one tree rooted at the ground: every body is the child of exactly
//! one joint, and following parents from any body reaches the ground (no cycles). Checked
//! here, with the file's places, before the runtime's own `Model::new` sees the joints.

use std::path::Path;

use serde_saphyr::Location;
use vdyn_formulation::model::{Joint, JointId};

use super::error::{ModelFileError, Place};
use super::schema::{ModelFile, GROUND};

/// Checks the tree of `joints` (built from `file`, read from `path`).
pub(crate) fn check_tree(
    path: &Path,
    file: &ModelFile,
    joints: &[Joint],
) -> Result<(), ModelFileError> {
    let error = |location: Location, key_path: String, message: String| {
        ModelFileError::new(path, Place::new(location, key_path), message)
    };
    let body_name = |b: usize| file.bodies[b].value.name.value.as_str();
    let mut parent_joint: Vec<Option<JointId>> = vec![None; file.bodies.len()];
    for (j, joint) in joints.iter().enumerate() {
        let joint_file = &file.joints[j].value;
        if joint.parent == Some(joint.child) {
            return Err(error(
                joint_file.child.referenced,
                format!("joints[{j}].child"),
                format!(
                    "joint `{}` connects body `{}` to itself",
                    joint.name,
                    body_name(joint.child)
                ),
            ));
        }
        if let Some(first) = parent_joint[joint.child] {
            return Err(error(
                joint_file.child.referenced,
                format!("joints[{j}].child"),
                format!(
                    "body `{}` is the child of two joints, `{}` (line {}) and `{}`; every body \
                     has exactly one parent joint",
                    body_name(joint.child),
                    joints[first].name,
                    file.joints[first].value.child.referenced.line(),
                    joint.name
                ),
            ));
        }
        parent_joint[joint.child] = Some(j);
    }
    if !joints.iter().any(|j| j.parent.is_none()) {
        return Err(error(
            file.joints
                .first()
                .map(|j| j.referenced)
                .unwrap_or(file.name.referenced),
            "joints".into(),
            format!(
                "no joint has `parent: {GROUND}`; the joints must form one tree rooted at the \
                 ground"
            ),
        ));
    }
    for (b, parent) in parent_joint.iter().enumerate() {
        if parent.is_none() {
            return Err(error(
                file.bodies[b].value.name.referenced,
                format!("bodies[{b}]"),
                format!(
                    "body `{}` has no parent joint (add a joint with `child: {}`); every body \
                     hangs from the ground through the joint tree",
                    body_name(b),
                    body_name(b)
                ),
            ));
        }
    }
    // Every body has one parent joint: walk up from each; meeting a body twice on one walk
    // without reaching the ground is a cycle. A walk stops at a body an earlier walk showed to
    // reach the ground, so all walks together take O(bodies) steps (a 2000-body chain took
    // 1.4 s when every walk went to the ground and searched its chain: fuzzing the reader).
    let mut reaches_ground = vec![false; file.bodies.len()];
    let mut walked_from = vec![usize::MAX; file.bodies.len()];
    for start in 0..file.bodies.len() {
        let mut chain: Vec<JointId> = Vec::new();
        let mut body = start;
        while !reaches_ground[body] {
            let Some(j) = parent_joint[body] else { break };
            if walked_from[body] == start {
                let pos = chain.iter().position(|&k| k == j).unwrap_or(0);
                let cycle: Vec<&str> = chain[pos..]
                    .iter()
                    .map(|&k| body_name(joints[k].child))
                    .chain(std::iter::once(body_name(joints[j].child)))
                    .collect();
                let joint_file = &file.joints[j].value;
                return Err(error(
                    joint_file.parent.referenced,
                    format!("joints[{j}].parent"),
                    format!(
                        "joint `{}`: the joints form a cycle ({}) that never reaches the \
                         ground; the joints must form one tree rooted at `{GROUND}`",
                        joints[j].name,
                        cycle.join(" <- ")
                    ),
                ));
            }
            walked_from[body] = start;
            chain.push(j);
            match joints[j].parent {
                Some(p) => body = p,
                None => break,
            }
        }
        for &j in &chain {
            reaches_ground[joints[j].child] = true;
        }
    }
    Ok(())
}
