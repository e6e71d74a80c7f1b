//! The kinematic tree (DESIGN §4): ground as the root node, one node per body, one edge per
//! joint (parent body -> child body). Paths, depths, ancestors and lowest common ancestors
//! are read off this graph.

use petgraph::graph::{DiGraph, NodeIndex};
use petgraph::visit::{Bfs, EdgeRef};
use petgraph::Direction;

use vdyn_formulation::model::{BodyId, CoordinateId, JointId, Model};

/// A node of the tree.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum TreeNode {
    Ground,
    Body(BodyId),
}

#[derive(Debug, Clone)]
pub struct KinematicTree {
    /// Edges run parent -> child and carry the joint.
    pub graph: DiGraph<TreeNode, JointId>,
    pub root: NodeIndex,
    /// `body_nodes[b]`: the node of body `b`.
    pub body_nodes: Vec<NodeIndex>,
    /// `joint_depth[j]`: 0 for a joint on the ground, else 1 + the depth of the joint above.
    pub joint_depth: Vec<usize>,
    /// `parent_joint[b]`: the joint whose child is body `b`.
    pub parent_joint: Vec<JointId>,
    /// `joint_child[j]`: the child body of joint `j`.
    pub joint_child: Vec<BodyId>,
    /// `joint_coordinates[j]`: the coordinates of joint `j`.
    pub joint_coordinates: Vec<Vec<CoordinateId>>,
}

impl KinematicTree {
    /// Builds the tree of a model (which `Model::new` has already checked to be one tree
    /// rooted at the ground).
    pub fn new(model: &Model) -> KinematicTree {
        let mut graph = DiGraph::new();
        let root = graph.add_node(TreeNode::Ground);
        let body_nodes: Vec<NodeIndex> = (0..model.bodies.len())
            .map(|b| graph.add_node(TreeNode::Body(b)))
            .collect();
        for (j, joint) in model.joints.iter().enumerate() {
            let parent = joint.parent.map_or(root, |p| body_nodes[p]);
            graph.add_edge(parent, body_nodes[joint.child], j);
        }
        // Depths by breadth-first search from the ground: a node's depth is its distance.
        let mut node_depth = vec![0usize; graph.node_count()];
        let mut bfs = Bfs::new(&graph, root);
        let mut joint_depth = vec![0usize; model.joints.len()];
        while let Some(node) = bfs.next(&graph) {
            for edge in graph.edges_directed(node, Direction::Outgoing) {
                node_depth[edge.target().index()] = node_depth[node.index()] + 1;
                joint_depth[*edge.weight()] = node_depth[node.index()];
            }
        }
        KinematicTree {
            graph,
            root,
            body_nodes,
            joint_depth,
            parent_joint: model.parent_joint.clone(),
            joint_child: model.joints.iter().map(|j| j.child).collect(),
            joint_coordinates: model
                .joints
                .iter()
                .map(|j| j.coordinates().collect())
                .collect(),
        }
    }

    /// The parent body of `body` (`None`: the ground).
    pub fn parent(&self, body: BodyId) -> Option<BodyId> {
        self.graph
            .neighbors_directed(self.body_nodes[body], Direction::Incoming)
            .next()
            .and_then(|n| match self.graph[n] {
                TreeNode::Ground => None,
                TreeNode::Body(b) => Some(b),
            })
    }

    /// The joints from the ground down to `body` (`None`: the ground, no joints), root first.
    pub fn path_joints(&self, body: Option<BodyId>) -> Vec<JointId> {
        let mut joints = Vec::new();
        let mut current = body;
        while let Some(b) = current {
            joints.push(self.parent_joint[b]);
            current = self.parent(b);
        }
        joints.reverse();
        joints
    }

    /// `path(i)` of DESIGN §4: the coordinates between the ground and body `i`, ascending.
    pub fn path(&self, body: Option<BodyId>) -> Vec<CoordinateId> {
        let mut coordinates: Vec<CoordinateId> = self
            .path_joints(body)
            .into_iter()
            .flat_map(|j| self.joint_coordinates[j].iter().copied())
            .collect();
        coordinates.sort_unstable();
        coordinates
    }

    /// The lowest common ancestor of two bodies (either may be the ground, `None`).
    pub fn lowest_common_ancestor(&self, a: Option<BodyId>, b: Option<BodyId>) -> Option<BodyId> {
        let path_a = self.path_joints(a);
        let path_b = self.path_joints(b);
        // Both paths start at the ground; the last joint they share leads to the LCA.
        path_a
            .iter()
            .zip(&path_b)
            .take_while(|(x, y)| x == y)
            .last()
            .map(|(&j, _)| self.child_of(j))
    }

    /// The child body of joint `j`.
    pub fn child_of(&self, j: JointId) -> BodyId {
        self.joint_child[j]
    }

    /// Whether joint `j` lies on the path from the ground to the child of joint `k`
    /// (ancestor of `k`, or `k` itself).
    pub fn is_ancestor_or_equal(&self, j: JointId, k: JointId) -> bool {
        self.path_joints(Some(self.child_of(k))).contains(&j)
    }
}
