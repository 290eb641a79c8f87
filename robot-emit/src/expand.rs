//! The macro boundary: `robot!("path.yaml")` to tokens, every problem a `compile_error!`
//! plus the skeleton of the type (never a panic).

use proc_macro2::{Delimiter, TokenStream, TokenTree};
use quote::quote;
use robot_spec::{SpecError, SpecErrors};

use crate::skeleton::{self, Known};
use crate::{robot_tokens_with, type_name};

/// A failed expansion: the error to report at the macro call and a fallback skeleton of the
/// robot type, so that user code naming it does not drown in follow-on errors.
#[derive(Debug)]
pub struct ExpandError {
    /// The error, spanned on the macro input.
    pub error: syn::Error,
    /// The robot type's full public surface with placeholder values (see the `skeleton`
    /// module), named after the description's `name` if it parsed, else after the file stem;
    /// when the file exists, also an `include_bytes!` of it so that fixing the file triggers
    /// a rebuild. Empty when the input is not a path literal.
    pub fallback: TokenStream,
}

/// The macro input: `"path"`, optionally preceded by `@runtime <path> ;`, the path through
/// which the generated code names robot-core's items (the `robot-dynamics` facade passes its
/// own `$crate`; the default is `::robot_core`).
fn split_runtime(input: TokenStream) -> (TokenStream, TokenStream) {
    let mut tokens = input.clone().into_iter().peekable();
    let is_marker = matches!(tokens.next(), Some(TokenTree::Punct(p)) if p.as_char() == '@')
        && matches!(tokens.next(), Some(TokenTree::Ident(i)) if i == "runtime");
    if !is_marker {
        return (quote!(::robot_core), input);
    }
    let mut path = TokenStream::new();
    for t in tokens.by_ref() {
        match &t {
            TokenTree::Punct(p) if p.as_char() == ';' => break,
            // `$crate` reaches a proc macro as an invisible group around the ident.
            TokenTree::Group(g) if g.delimiter() == Delimiter::None => path.extend(g.stream()),
            _ => path.extend([t]),
        }
    }
    (path, tokens.collect())
}

/// The body of `robot!("path.yaml")`: `input` is the macro input (one string literal, a path
/// relative to `manifest_dir`, the calling crate's `CARGO_MANIFEST_DIR`; see
/// [`manifest_dir`]). Reads, parses, validates, derives and emits; every problem is an
/// [`ExpandError`], never a panic.
pub fn try_expand(
    input: TokenStream,
    manifest_dir: Option<&str>,
) -> Result<TokenStream, ExpandError> {
    let (core, input) = split_runtime(input);
    let lit: syn::LitStr = syn::parse2(input).map_err(|e| ExpandError {
        error: syn::Error::new(
            e.span(),
            "expected the path of a robot description as a string literal, \
             e.g. `robot!(\"robots/kr5_arc.yaml\")`",
        ),
        fallback: TokenStream::new(),
    })?;
    let rel = lit.value();
    let stem = std::path::Path::new(&rel)
        .file_stem()
        .map(|s| s.to_string_lossy().into_owned())
        .unwrap_or_default();
    let fail = |message: String, known: Known, include: Option<&str>| ExpandError {
        error: syn::Error::new(lit.span(), message),
        fallback: skeleton::tokens(&known, &core, include),
    };
    let by_stem = || Known {
        name: stem.clone(),
        joints: None,
    };
    let invalid = |e: SpecErrors| format!("invalid robot description\n{e}");
    let Some(dir) = manifest_dir else {
        return Err(fail(
            "CARGO_MANIFEST_DIR is not set: robot! resolves its path relative to the \
             crate directory, so it must be expanded by cargo"
                .to_owned(),
            by_stem(),
            None,
        ));
    };
    let full = std::path::Path::new(dir).join(&rel);
    let full_str = full.to_string_lossy().into_owned();
    let meta = std::fs::metadata(&full)
        .map_err(|e| fail(invalid(unreadable(&rel, &e)), by_stem(), None))?;
    if meta.len() > robot_spec::parse::MAX_INPUT_BYTES as u64 {
        let e = SpecError::without_location(
            &rel,
            format!(
                "file is too large: {} bytes, the limit is {} bytes",
                meta.len(),
                robot_spec::parse::MAX_INPUT_BYTES
            ),
            None,
        );
        return Err(fail(invalid(e.into()), by_stem(), Some(&full_str)));
    }
    let text = std::fs::read_to_string(&full)
        .map_err(|e| fail(invalid(unreadable(&rel, &e)), by_stem(), Some(&full_str)))?;
    // Errors name the file as the user wrote it, so messages do not depend on the machine.
    let dir = full.parent().unwrap_or(std::path::Path::new(dir));
    let is_urdf = robot_spec::urdf::is_urdf_path(&full);
    let loaded = if is_urdf {
        robot_spec::urdf::from_str(&text, &rel, &robot_spec::urdf::UrdfOptions::default())
            .map(|u| u.robot)
    } else {
        robot_spec::load_str_in(&text, &rel, dir)
    };
    match loaded {
        Ok(robot) => {
            let mut tokens = robot_tokens_with(
                &robot,
                &robot_spec::derive::derive(&robot),
                Some(&full_str),
                &core,
            );
            // A description that takes its arm from a URDF: cargo rebuilds when either
            // file changes.
            if let Ok(raw) = robot_spec::parse::parse_str(&text, &rel)
                && let Some(u) = &raw.urdf
                && !is_urdf
            {
                let urdf = dir.join(&u.value).to_string_lossy().into_owned();
                tokens.extend(quote!(
                    const _: &[u8] = ::core::include_bytes!(#urdf);
                ));
            }
            Ok(tokens)
        }
        Err(e) => {
            // A description that parses but fails validation still says what it meant.
            let parsed = if is_urdf {
                Err(e.clone())
            } else {
                robot_spec::parse::parse_str(&text, &rel)
            };
            let known = match parsed {
                Ok(raw) => Known {
                    name: raw.name.value.clone(),
                    joints: raw.joints.as_ref().map(|js| {
                        js.value
                            .iter()
                            .map(|j| j.value.name.value.clone())
                            .collect()
                    }),
                },
                Err(_) => by_stem(),
            };
            Err(fail(invalid(e), known, Some(&full_str)))
        }
    }
}

/// The file `rel` could not be read. A missing file whose path is a bare name gets a hint at
/// the shipped robots, which are ready-made types rather than names `robot!` resolves.
fn unreadable(rel: &str, err: &std::io::Error) -> SpecErrors {
    let mut e = SpecErrors::io(rel, err);
    if err.kind() == std::io::ErrorKind::NotFound {
        let bare = !rel.contains(['/', '\\', '.']);
        let help = if bare {
            format!(
                "the path is relative to the crate's directory (CARGO_MANIFEST_DIR); a robot \
                 shipped with robot-energy is already generated: `robot_generated::{}` in the \
                 `robot-generated` crate (or copy its YAML into this crate)",
                type_name(rel)
            )
        } else {
            "the path is relative to the crate's directory (CARGO_MANIFEST_DIR)".to_owned()
        };
        for x in &mut e.errors {
            x.help = Some(help.clone());
        }
    }
    e
}

/// The directory `robot!` paths are relative to: `DH_MACRO_MANIFEST_DIR` if set, else
/// `CARGO_MANIFEST_DIR`. The override exists for compile-fail tests, which trybuild builds
/// in a scratch crate whose manifest directory does not hold the test's files.
pub fn manifest_dir() -> Option<String> {
    std::env::var("DH_MACRO_MANIFEST_DIR")
        .ok()
        .or_else(|| std::env::var("CARGO_MANIFEST_DIR").ok())
}

/// [`try_expand`] with errors turned into `compile_error!` plus the fallback skeleton.
pub fn expand(input: TokenStream, manifest_dir: Option<&str>) -> TokenStream {
    match try_expand(input, manifest_dir) {
        Ok(t) => t,
        Err(e) => {
            let mut t = e.error.to_compile_error();
            t.extend(e.fallback);
            t
        }
    }
}
