//! The link graph as a tree rooted at `base_link`, its joints sorted parents-first.

use super::{BASE_LINK, Joint, Link};
use crate::error::ModelError;

/// Sorts joints parents-first and checks the link graph is a tree rooted at `base_link`.
pub(super) fn tree_order(
    links: &[Link],
    joints: &[Joint],
    base: usize,
) -> Result<Vec<usize>, ModelError> {
    let mut parent_joint = vec![None; links.len()];
    for (k, j) in joints.iter().enumerate() {
        if parent_joint[j.child].replace(k).is_some() {
            return Err(ModelError::Topology {
                detail: format!(
                    "link `{}` has more than one parent joint",
                    links[j.child].name
                ),
            });
        }
    }
    if let Some(k) = parent_joint[base] {
        return Err(ModelError::Topology {
            detail: format!(
                "`{BASE_LINK}` must be the root, but joint `{}` has it as child",
                joints[k].name
            ),
        });
    }
    let mut order = Vec::with_capacity(joints.len());
    let mut reached = vec![false; links.len()];
    reached[base] = true;
    let mut frontier = vec![base];
    while let Some(l) = frontier.pop() {
        for (k, j) in joints.iter().enumerate() {
            if j.parent == l {
                if reached[j.child] {
                    return Err(ModelError::Topology {
                        detail: format!("link `{}` closes a loop", links[j.child].name),
                    });
                }
                reached[j.child] = true;
                order.push(k);
                frontier.push(j.child);
            }
        }
    }
    if let Some(l) = reached.iter().position(|r| !r) {
        return Err(ModelError::Topology {
            detail: format!("link `{}` is not connected to `{BASE_LINK}`", links[l].name),
        });
    }
    Ok(order)
}
