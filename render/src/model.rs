//! Loading fish models with the `gltf` crate: any glTF 2.0 mesh, skinned to a backbone
//! chain or not, becomes a [`FishModel`] the renderer poses from the runtime's joint angles.
//!
//! Convention: the fish's long axis is +x with the nose at the smallest x (the shipped
//! models, and the fish model's backbone "resting along +x" (docs/model.md, "Swimming")). Models are normalised to length 1.

use std::path::{Path, PathBuf};

use bytemuck::{Pod, Zeroable};
use glam::Vec3;
use shoal_schema::Species;

use crate::assets::{FishMesh, weights_at};

/// Most joints the renderer poses per fish.
pub const MAX_JOINTS: usize = 16;

/// One vertex as the GPU reads it.
#[repr(C)]
#[derive(Debug, Clone, Copy, PartialEq, Pod, Zeroable)]
pub struct FishVertex {
    /// Position, body along x in [0, 1].
    pub position: [f32; 3],
    /// Normal.
    pub normal: [f32; 3],
    /// Linear RGB colour.
    pub color: [f32; 3],
    /// Joint indices.
    pub joints: [u32; 4],
    /// Joint weights, summing to 1.
    pub weights: [f32; 4],
}

/// Why a model could not be loaded.
#[derive(Debug, thiserror::Error)]
pub enum ModelError {
    /// The file is missing or not glTF.
    #[error("could not read glTF model `{}`", path.display())]
    Read {
        /// The file.
        path: PathBuf,
        /// Why.
        #[source]
        source: gltf::Error,
    },
    /// A buffer the model names cannot be had: outside the project, missing, not a
    /// file, too large, or a malformed URI.
    #[error("glTF model `{}`: buffer {index} (`{uri}`) {why}", path.display())]
    Buffer {
        /// The model file.
        path: PathBuf,
        /// The buffer's index.
        index: usize,
        /// Its URI as written (cut short when long).
        uri: String,
        /// What is wrong with it.
        why: String,
    },
    /// The file has no mesh.
    #[error("glTF model `{}` has no mesh", path.display())]
    NoMesh {
        /// The file.
        path: PathBuf,
    },
    /// A primitive lacks positions.
    #[error("glTF model `{}`: its mesh has no POSITION attribute", path.display())]
    NoPositions {
        /// The file.
        path: PathBuf,
    },
    /// The skin is not a backbone.
    #[error("glTF model `{}`: skin joint `{joint}` is not a child of the joint before it, so the joints do not form a chain", path.display())]
    NotAChain {
        /// The file.
        path: PathBuf,
        /// The offending joint's name or index.
        joint: String,
    },
}

/// A fish mesh ready to pose: vertices, triangles and its backbone.
#[derive(Debug, Clone, PartialEq)]
pub struct FishModel {
    /// Vertices.
    pub vertices: Vec<FishVertex>,
    /// Triangle indices.
    pub indices: Vec<u32>,
    /// Rest x of each joint along the normalised body.
    pub joint_x: Vec<f32>,
    /// Whether the file had a skin (otherwise weights were derived from x).
    pub skinned: bool,
}

impl FishModel {
    /// The model for a species: its glTF file, or a body generated from its look.
    ///
    /// # Errors
    /// The species names a model that cannot be loaded.
    pub fn for_species(species: &Species) -> Result<Self, ModelError> {
        match &species.model {
            Some(path) => Self::load(path, species.swim.bones),
            None => Ok(Self::from_mesh(&FishMesh::build(
                &species.file.look,
                species.swim.bones,
            ))),
        }
    }

    /// Wraps a generated mesh.
    #[must_use]
    pub fn from_mesh(mesh: &FishMesh) -> Self {
        let vertices = (0..mesh.positions.len())
            .map(|i| FishVertex {
                position: mesh.positions[i],
                normal: mesh.normals[i],
                color: mesh.colors[i],
                joints: mesh.joints[i].map(u32::from),
                weights: mesh.weights[i],
            })
            .collect();
        Self {
            vertices,
            indices: mesh.indices.clone(),
            joint_x: mesh.joint_x.clone(),
            skinned: true,
        }
    }

    /// Loads a glTF file. A mesh without a skin gets `bones` joints along its long axis.
    ///
    /// # Errors
    /// A missing file, a file with no mesh, or a skin whose joints are not a chain.
    pub fn load(path: &Path, bones: u32) -> Result<Self, ModelError> {
        let (doc, buffers) = read_gltf(path)?;
        let node = doc
            .nodes()
            .find(|n| n.mesh().is_some())
            .ok_or_else(|| ModelError::NoMesh {
                path: path.to_owned(),
            })?;
        let mesh = node.mesh().ok_or_else(|| ModelError::NoMesh {
            path: path.to_owned(),
        })?;
        let Primitives {
            positions,
            normals,
            colors,
            joints,
            weights,
            indices,
        } = read_primitives(&mesh, &buffers, path)?;
        if positions.is_empty() {
            return Err(ModelError::NoMesh {
                path: path.to_owned(),
            });
        }
        // Normalise: nose at x = 0, length 1.
        let (lo, hi) = positions
            .iter()
            .fold((f32::MAX, f32::MIN), |(a, b), p| (a.min(p[0]), b.max(p[0])));
        let scale = 1.0 / (hi - lo).max(1e-6);
        let norm = |x: f32| (x - lo) * scale;
        let skin = node.skin();
        let skinned = skin.is_some();
        let joint_x: Vec<f32> = if let Some(skin) = skin {
            chain_x(&skin, path)?.into_iter().map(norm).collect()
        } else {
            let n = bones.clamp(2, 64);
            #[expect(clippy::cast_precision_loss, reason = "at most 64 joints")]
            (0..n).map(|j| j as f32 / n as f32).collect()
        };
        let vertices = positions
            .iter()
            .enumerate()
            .map(|(i, p)| {
                let position = [norm(p[0]), p[1] * scale, p[2] * scale];
                let (j, w) = if skinned {
                    let sum: f32 = weights[i].iter().sum();
                    let w = if sum > 0.0 {
                        weights[i].map(|w| w / sum)
                    } else {
                        [1.0, 0.0, 0.0, 0.0]
                    };
                    (joints[i], w)
                } else {
                    weights_at(position[0], &joint_x)
                };
                FishVertex {
                    position,
                    normal: normals[i],
                    color: colors[i],
                    joints: j.map(|j| u32::from(j).min(u32::try_from(MAX_JOINTS - 1).unwrap_or(0))),
                    weights: w,
                }
            })
            .collect();
        Ok(Self {
            vertices,
            indices,
            joint_x,
            skinned,
        })
    }

    /// Joint positions and angles for the given backbone angles: `(x, z, θ, rest_x)` per
    /// joint, the form the vertex shader reads.
    #[must_use]
    pub fn chain(&self, angles: &[f32]) -> Vec<[f32; 4]> {
        let mut out = Vec::with_capacity(self.joint_x.len());
        let mut p = Vec3::new(self.joint_x.first().copied().unwrap_or(0.0), 0.0, 0.0);
        for (j, &rest) in self.joint_x.iter().enumerate() {
            let theta = angles.get(j).copied().unwrap_or(0.0);
            out.push([p.x, p.z, theta, rest]);
            let next = self.joint_x.get(j + 1).copied().unwrap_or(1.0);
            p += (next - rest) * Vec3::new(theta.cos(), 0.0, theta.sin());
        }
        out
    }

    /// Poses every vertex on the CPU, exactly as the vertex shader does (for tests and
    /// tools).
    #[must_use]
    pub fn pose(&self, angles: &[f32]) -> Vec<Vec3> {
        let chain = self.chain(angles);
        self.vertices
            .iter()
            .map(|v| {
                let p = Vec3::from(v.position);
                (0..4)
                    .map(|k| {
                        let Some(&[jx, jz, theta, rest]) = chain.get(v.joints[k] as usize) else {
                            return Vec3::ZERO;
                        };
                        let local = p - Vec3::new(rest, 0.0, 0.0);
                        let (s, c) = theta.sin_cos();
                        let rotated = Vec3::new(
                            local.x * c - local.z * s,
                            local.y,
                            local.x * s + local.z * c,
                        );
                        (rotated + Vec3::new(jx, 0.0, jz)) * v.weights[k]
                    })
                    .sum()
            })
            .collect()
    }
}

/// Vertex attributes of every primitive of a mesh, concatenated.
struct Primitives {
    positions: Vec<[f32; 3]>,
    normals: Vec<[f32; 3]>,
    colors: Vec<[f32; 3]>,
    joints: Vec<[u16; 4]>,
    weights: Vec<[f32; 4]>,
    indices: Vec<u32>,
}

fn read_primitives(
    mesh: &gltf::Mesh<'_>,
    buffers: &[gltf::buffer::Data],
    path: &Path,
) -> Result<Primitives, ModelError> {
    let mut positions = Vec::new();
    let mut normals = Vec::new();
    let mut colors = Vec::new();
    let mut joints = Vec::new();
    let mut weights = Vec::new();
    let mut indices = Vec::new();
    for primitive in mesh.primitives() {
        let reader = primitive.reader(|b| buffers.get(b.index()).map(|d| &d.0[..]));
        let base = u32::try_from(positions.len()).unwrap_or(u32::MAX);
        let pos: Vec<[f32; 3]> = reader
            .read_positions()
            .ok_or_else(|| ModelError::NoPositions {
                path: path.to_owned(),
            })?
            .collect();
        let n = pos.len();
        let base_color = primitive
            .material()
            .pbr_metallic_roughness()
            .base_color_factor();
        normals.extend(
            reader
                .read_normals()
                .map_or_else(|| vec![[0.0, 1.0, 0.0]; n], Iterator::collect),
        );
        let c: Vec<[f32; 3]> = reader
            .read_colors(0)
            .map_or_else(|| vec![[1.0; 3]; n], |c| c.into_rgb_f32().collect());
        colors.extend(c.iter().map(|c| [0, 1, 2].map(|k| c[k] * base_color[k])));
        joints.extend(
            reader
                .read_joints(0)
                .map_or_else(|| vec![[0u16; 4]; n], |j| j.into_u16().collect()),
        );
        weights.extend(
            reader
                .read_weights(0)
                .map_or_else(|| vec![[0.0; 4]; n], |w| w.into_f32().collect()),
        );
        match reader.read_indices() {
            Some(ix) => indices.extend(ix.into_u32().map(|i| base + i)),
            None => indices.extend((0..u32::try_from(n).unwrap_or(0)).map(|i| base + i)),
        }
        positions.extend(pos);
    }
    Ok(Primitives {
        positions,
        normals,
        colors,
        joints,
        weights,
        indices,
    })
}

pub use shoal_schema::validate::model::MAX_MODEL_BYTES;

/// Reads a glTF or GLB file and its buffers. Shoal resolves every buffer itself rather
/// than through the importer: a `data:` URI is decoded (within the size cap), any other
/// URI must name, after percent-decoding, a regular file inside the project, relative to
/// the model; images are never read (fish are coloured by their vertices).
fn read_gltf(path: &Path) -> Result<(gltf::Document, Vec<gltf::buffer::Data>), ModelError> {
    let read = |source| ModelError::Read {
        path: path.to_owned(),
        source,
    };
    let bytes =
        shoal_schema::read_capped(path, MAX_MODEL_BYTES).map_err(|e| read(gltf::Error::Io(e)))?;
    let gltf::Gltf { document, mut blob } = gltf::Gltf::from_slice(&bytes).map_err(read)?;
    let mut buffers = Vec::new();
    for (index, buffer) in document.buffers().enumerate() {
        let fail = |uri: &str, why: &str| ModelError::Buffer {
            path: path.to_owned(),
            index,
            uri: uri.chars().take(60).collect(),
            why: why.to_owned(),
        };
        let mut data = match buffer.source() {
            gltf::buffer::Source::Bin => blob
                .take()
                .ok_or_else(|| fail("BIN", "is missing: the file has no binary chunk"))?,
            gltf::buffer::Source::Uri(uri) => {
                shoal_schema::validate::model::read_uri(path, uri).map_err(|why| fail(uri, &why))?
            }
        };
        if data.len() < buffer.length() {
            return Err(fail(
                "",
                &format!(
                    "holds {} bytes, fewer than the {} it declares",
                    data.len(),
                    buffer.length()
                ),
            ));
        }
        data.truncate(buffer.length());
        buffers.push(gltf::buffer::Data(data));
    }
    Ok((document, buffers))
}

/// Rest x of each joint of a skin, checking the joints form a parent → child chain.
fn chain_x(skin: &gltf::Skin<'_>, path: &Path) -> Result<Vec<f32>, ModelError> {
    let joints: Vec<gltf::Node<'_>> = skin.joints().collect();
    let mut xs = Vec::with_capacity(joints.len());
    let mut x = 0.0;
    for (i, joint) in joints.iter().enumerate() {
        if i > 0 && !joints[i - 1].children().any(|c| c.index() == joint.index()) {
            return Err(ModelError::NotAChain {
                path: path.to_owned(),
                joint: joint.name().map_or_else(|| i.to_string(), str::to_owned),
            });
        }
        let (t, _, _) = joint.transform().decomposed();
        x += t[0];
        xs.push(x);
    }
    Ok(xs)
}
