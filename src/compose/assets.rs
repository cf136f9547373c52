//! The files a composed model reads (meshes, textures, height fields, skins): made absolute
//! before the parts are joined, since each part's names are relative to its own file and its own
//! `meshdir` / `texturedir`, then written relative to the folder the model goes to where they lie
//! inside it (absolute otherwise). A cube or skybox texture given a file per face is refused:
//! `mujoco-rs` can set those six paths but not read them, so they could not be carried over.

use std::path::{Path, PathBuf};

use mujoco_rs::prelude::*;

use super::ComposeError;

/// Refuses a cube or skybox texture of `spec` (read from `file`) that takes its faces from
/// files of their own (`fileright` ... `fileback`): one with neither a `file` nor a builtin
/// pattern.
pub fn refuse_cube_faces(spec: &mut MjSpec, file: &Path) -> Result<(), ComposeError> {
    for t in spec.texture_iter_mut() {
        let cube = matches!(
            t.type_(),
            MjtTexture::mjTEXTURE_CUBE | MjtTexture::mjTEXTURE_SKYBOX
        );
        if cube
            && t.file().is_empty()
            && t.builtin() == mujoco_rs::wrappers::mj_editing::MjtBuiltin::mjBUILTIN_NONE
        {
            let name = t.name();
            return Err(ComposeError::CubeFaces {
                path: file.to_path_buf(),
                texture: if name.is_empty() {
                    "(unnamed)".into()
                } else {
                    name.to_string()
                },
            });
        }
    }
    Ok(())
}

/// Every asset file of `spec` (read from `file`) made absolute.
pub fn make_absolute(spec: &mut MjSpec, file: &Path) {
    let base =
        std::path::absolute(super::folder_of(file)).unwrap_or_else(|_| super::folder_of(file));
    let meshdir = base.join(spec.compiler().meshdir());
    let texturedir = base.join(spec.compiler().texturedir());
    rewrite_files(spec, |kind, name| {
        let dir = match kind {
            Kind::MeshDir => &meshdir,
            Kind::TextureDir => &texturedir,
        };
        (!name.is_empty() && Path::new(name).is_relative())
            .then(|| dir.join(name).display().to_string())
    });
    spec.compiler_mut().set_meshdir("");
    spec.compiler_mut().set_texturedir("");
}

/// Every asset file of `spec` under `dir` made relative to it.
pub fn make_relative(spec: &mut MjSpec, dir: &Path) {
    let dir = std::path::absolute(dir).unwrap_or_else(|_| dir.to_path_buf());
    rewrite_files(spec, |_, name| {
        let inside = PathBuf::from(name).strip_prefix(&dir).ok()?.to_path_buf();
        Some(inside.display().to_string())
    });
}

/// Which compiler folder an asset's file name is relative to.
enum Kind {
    /// `meshdir`: meshes, height fields, skins.
    MeshDir,
    /// `texturedir`: textures.
    TextureDir,
}

/// Each asset file name of `spec` replaced by what `new` gives for it (kept where it gives
/// `None`).
fn rewrite_files(spec: &mut MjSpec, new: impl Fn(Kind, &str) -> Option<String>) {
    for m in spec.mesh_iter_mut() {
        if let Some(p) = new(Kind::MeshDir, m.file()) {
            m.set_file(&p);
        }
    }
    for h in spec.hfield_iter_mut() {
        if let Some(p) = new(Kind::MeshDir, h.file()) {
            h.set_file(&p);
        }
    }
    for s in spec.skin_iter_mut() {
        if let Some(p) = new(Kind::MeshDir, s.file()) {
            s.set_file(&p);
        }
    }
    for t in spec.texture_iter_mut() {
        if let Some(p) = new(Kind::TextureDir, t.file()) {
            t.set_file(&p);
        }
    }
}
