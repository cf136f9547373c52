//! The files a MuJoCo model reads when it compiles, found as MuJoCo finds them (its XML
//! reference): `<include file>` relative to the main model file's folder, nested includes too;
//! `<mesh>`, `<hfield>`, `<skin>` and `<flexcomp>` files under `<compiler meshdir>`, `<texture>`
//! files (`file`, `fileright` ... `fileback`) under `<compiler texturedir>`, either falling back
//! to `assetdir`, a relative folder taken from the main model file's folder, an absolute file
//! or folder as it is, `strippath` keeping only the file name; the last `<compiler>` setting
//! wins for the whole model. An `<asset><model file>` is a model of its own, its files found
//! from its own folder.
//!
//! `load_mjcf` opens each of them before MuJoCo does (a FIFO, a device or a directory refused
//! by name), and a sweep hashes them into its provenance.

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

use xml::reader::{EventReader, XmlEvent};

use super::error::ModelError;
use crate::input_file::{read_bounded, Links, MODEL_LIMIT};

/// A file a model references.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Referenced {
    /// As the model gives it, relative to the model file's folder (absolute if given so).
    pub given: PathBuf,
    /// Where it is read from.
    pub resolved: PathBuf,
    /// The file that names it.
    pub by: PathBuf,
}

/// One element of the assembled model: its name and attributes, and the file it is in.
struct Element {
    name: String,
    attributes: BTreeMap<String, String>,
    file: PathBuf,
}

/// Texture attributes naming files.
const TEXTURE_FILES: [&str; 7] = [
    "file",
    "fileright",
    "fileleft",
    "fileup",
    "filedown",
    "filefront",
    "fileback",
];

/// Elements whose `file` lies under `meshdir`.
const MESH_DIR_ELEMENTS: [&str; 4] = ["mesh", "hfield", "skin", "flexcomp"];

/// Every file the model at `model` reads, includes first, in the order the model names them,
/// each once. A model or an included file that cannot be read or parsed is an error naming it
/// (an included one with the file that includes it); the other files are not opened here.
pub fn model_files(model: &Path) -> Result<Vec<Referenced>, ModelError> {
    let mut out = Vec::new();
    collect_model(model, Path::new(""), &mut out, 0)?;
    let mut seen = std::collections::HashSet::new();
    out.retain(|r| seen.insert(r.resolved.clone()));
    Ok(out)
}

/// The files of the model at `model`, its given paths prefixed with `prefix`.
fn collect_model(
    model: &Path,
    prefix: &Path,
    out: &mut Vec<Referenced>,
    depth: usize,
) -> Result<(), ModelError> {
    if depth > 16 {
        return Err(ModelError::Xml {
            path: model.to_path_buf(),
            message: "models nested more than 16 deep (an <asset><model> cycle?)".into(),
        });
    }
    let dir = model.parent().unwrap_or(Path::new("")).to_path_buf();
    let bytes = read_bounded(model, MODEL_LIMIT, Links::Follow).map_err(ModelError::File)?;
    let mut assembly = Assembly {
        elements: Vec::new(),
        included: vec![model.to_path_buf()],
        referenced: out,
    };
    assemble(model, &bytes, &dir, prefix, &mut assembly)?;
    let elements = assembly.elements;
    let dirs = AssetDirs::of(&elements);
    for e in &elements {
        let attrs: &[&str] = match e.name.as_str() {
            "texture" => &TEXTURE_FILES,
            n if MESH_DIR_ELEMENTS.contains(&n) => &["file"],
            "model" => &["file"],
            _ => continue,
        };
        for attr in attrs {
            let Some(file) = e.attributes.get(*attr) else {
                continue;
            };
            let r = if e.name == "model" {
                let r = reference(&dir, prefix, None, false, file, &e.file);
                let sub_prefix = r.given.parent().unwrap_or(Path::new("")).to_path_buf();
                let sub = r.resolved.clone();
                out.push(r);
                collect_model(&sub, &sub_prefix, out, depth + 1)?;
                continue;
            } else if e.name == "texture" {
                reference(&dir, prefix, dirs.texture(), dirs.strip, file, &e.file)
            } else {
                reference(&dir, prefix, dirs.mesh(), dirs.strip, file, &e.file)
            };
            out.push(r);
        }
    }
    Ok(())
}

/// What assembling one model gathers: its elements in document order, the files included so
/// far (the model's own file first), and the included files as references.
struct Assembly<'a> {
    elements: Vec<Element>,
    included: Vec<PathBuf>,
    referenced: &'a mut Vec<Referenced>,
}

/// Reads `file` (its `bytes`) and the files it includes into `assembly`, in document order;
/// includes are found from `dir`, their given paths prefixed with `prefix`.
fn assemble(
    file: &Path,
    bytes: &[u8],
    dir: &Path,
    prefix: &Path,
    assembly: &mut Assembly<'_>,
) -> Result<(), ModelError> {
    let bad = |message: String| ModelError::Xml {
        path: file.to_path_buf(),
        message,
    };
    for event in EventReader::new(bytes) {
        let event = event.map_err(|e| bad(e.to_string()))?;
        let XmlEvent::StartElement {
            name, attributes, ..
        } = event
        else {
            continue;
        };
        let attributes: BTreeMap<String, String> = attributes
            .into_iter()
            .map(|a| (a.name.local_name, a.value))
            .collect();
        if name.local_name != "include" {
            assembly.elements.push(Element {
                name: name.local_name,
                attributes,
                file: file.to_path_buf(),
            });
            continue;
        }
        let given = attributes
            .get("file")
            .ok_or_else(|| bad("an <include> without a file".into()))?;
        let r = reference(dir, prefix, None, false, given, file);
        if assembly.included.contains(&r.resolved) {
            return Err(bad(format!(
                "includes {} a second time (MuJoCo includes a file at most once)",
                r.given.display()
            )));
        }
        assembly.included.push(r.resolved.clone());
        let next = r.resolved.clone();
        let text = read_bounded(&next, MODEL_LIMIT, Links::Follow).map_err(|source| {
            ModelError::Referenced {
                by: file.to_path_buf(),
                source,
            }
        })?;
        assembly.referenced.push(r);
        assemble(&next, &text, dir, prefix, assembly)?;
    }
    Ok(())
}

/// The `<compiler>` folders, the last setting of each winning.
#[derive(Default)]
struct AssetDirs {
    mesh: Option<String>,
    texture: Option<String>,
    asset: Option<String>,
    strip: bool,
}

impl AssetDirs {
    fn of(elements: &[Element]) -> AssetDirs {
        let mut d = AssetDirs::default();
        for e in elements.iter().filter(|e| e.name == "compiler") {
            let a = &e.attributes;
            d.mesh = a.get("meshdir").cloned().or(d.mesh);
            d.texture = a.get("texturedir").cloned().or(d.texture);
            d.asset = a.get("assetdir").cloned().or(d.asset);
            if let Some(s) = a.get("strippath") {
                d.strip = s == "true";
            }
        }
        d
    }

    fn mesh(&self) -> Option<&str> {
        self.mesh.as_deref().or(self.asset.as_deref())
    }

    fn texture(&self) -> Option<&str> {
        self.texture.as_deref().or(self.asset.as_deref())
    }
}

/// `file` as MuJoCo resolves it from the model's folder `dir` and the asset folder `sub`.
fn reference(
    dir: &Path,
    prefix: &Path,
    sub: Option<&str>,
    strip: bool,
    file: &str,
    by: &Path,
) -> Referenced {
    let mut file = PathBuf::from(file);
    if strip {
        file = file.file_name().map(PathBuf::from).unwrap_or(file);
    }
    let given = match sub {
        _ if file.is_absolute() => file,
        Some(s) => Path::new(s).join(file),
        None => file,
    };
    let resolved = if given.is_absolute() {
        given.clone()
    } else {
        dir.join(&given)
    };
    let given = if given.is_absolute() {
        given
    } else {
        prefix.join(given)
    };
    Referenced {
        given,
        resolved,
        by: by.to_path_buf(),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn write(dir: &Path, rel: &str, text: &str) {
        let path = dir.join(rel);
        std::fs::create_dir_all(path.parent().unwrap()).unwrap();
        std::fs::write(path, text).unwrap();
    }

    fn given(files: &[Referenced]) -> Vec<String> {
        files
            .iter()
            .map(|r| r.given.display().to_string())
            .collect()
    }

    #[test]
    fn includes_meshes_textures_and_heightfields_resolve_as_mujoco_resolves_them() {
        let tmp = tempfile::tempdir().unwrap();
        let d = tmp.path();
        write(
            d,
            "m/arm.xml",
            r#"<mujoco><compiler assetdir="assets" texturedir="tex"/>
            <include file="parts/body.xml"/>
            <asset><mesh file="link.stl"/><texture type="cube" fileright="r.png" fileleft="l.png"/>
            <hfield name="h" file="/abs/h.png"/></asset></mujoco>"#,
        );
        write(
            d,
            "m/parts/body.xml",
            r#"<mujoco><include file="parts/deeper.xml"/><asset><skin file="s.skn"/></asset></mujoco>"#,
        );
        write(
            d,
            "m/parts/deeper.xml",
            r#"<mujoco><compiler meshdir="meshes"/></mujoco>"#,
        );
        let files = model_files(&d.join("m/arm.xml")).unwrap();
        assert_eq!(
            given(&files),
            [
                "parts/body.xml",
                "parts/deeper.xml",
                "meshes/s.skn",
                "meshes/link.stl",
                "tex/r.png",
                "tex/l.png",
                "/abs/h.png"
            ]
        );
        assert_eq!(files[3].resolved, d.join("m/meshes/link.stl"));
        assert_eq!(files[0].by, d.join("m/arm.xml"));
    }

    #[test]
    fn strippath_keeps_only_the_name_and_an_absolute_folder_is_taken_as_it_is() {
        let tmp = tempfile::tempdir().unwrap();
        let d = tmp.path();
        write(
            d,
            "a.xml",
            r#"<mujoco><compiler strippath="true" meshdir="/opt/meshes"/>
            <asset><mesh file="x/y/link.obj"/></asset></mujoco>"#,
        );
        let files = model_files(&d.join("a.xml")).unwrap();
        assert_eq!(given(&files), ["/opt/meshes/link.obj"]);
    }

    #[test]
    fn a_model_that_cannot_be_parsed_or_includes_twice_is_an_error_naming_the_file() {
        let tmp = tempfile::tempdir().unwrap();
        let d = tmp.path();
        write(d, "bad.xml", "<mujoco><asset></mujoco>");
        let err = model_files(&d.join("bad.xml")).unwrap_err().to_string();
        assert!(err.contains("bad.xml"), "{err}");
        write(
            d,
            "twice.xml",
            r#"<mujoco><include file="p.xml"/><include file="p.xml"/></mujoco>"#,
        );
        write(d, "p.xml", "<mujoco><size/></mujoco>");
        let err = model_files(&d.join("twice.xml")).unwrap_err().to_string();
        assert!(err.contains("twice.xml") && err.contains("p.xml"), "{err}");
        write(
            d,
            "gone.xml",
            r#"<mujoco><include file="none.xml"/></mujoco>"#,
        );
        let err = model_files(&d.join("gone.xml")).unwrap_err().to_string();
        assert!(err.contains("none.xml"), "{err}");
    }
}
