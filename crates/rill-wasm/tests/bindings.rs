//! The TypeScript declarations of the module's exports, generated from
//! their Rust signatures: every `#[no_mangle] extern "C" fn` of `src/lib.rs`
//! and `src/bodies.rs` is one method of `RillExports` and one name of
//! `FUNCTIONS` in `packages/rill/src/exports.gen.ts`, with the first paragraph
//! of its doc comment. The test fails when that file differs from what the
//! signatures give; `RILL_BLESS=1 cargo test -p rill-wasm --test bindings`
//! writes it. The threaded module's own functions (`src/threads.rs`, which
//! only the pool's start-up calls) are `ThreadFunctions` and
//! `THREAD_FUNCTIONS` there; the globals and `__wasm_init_tls` that the
//! linker exports for it are declared by hand in `packages/rill/src/threads.ts`.

use std::fmt::Write as _;
use std::path::Path;

const SOURCES: [&str; 2] = ["src/lib.rs", "src/bodies.rs"];
/// The threaded module's own exports (feature `threads`).
const THREAD_SOURCES: [&str; 1] = ["src/threads.rs"];
const OUT: &str = "../../packages/rill/src/exports.gen.ts";

/// The TypeScript type of a parameter or result: every one is a number in
/// WebAssembly (pointers are byte offsets into the module's memory).
fn ts_type(t: &syn::Type, at: &str) -> &'static str {
    match t {
        syn::Type::Ptr(_) => "number",
        syn::Type::Path(p) => {
            let name = p.path.segments.last().map(|s| s.ident.to_string());
            match name.as_deref() {
                Some("u32" | "i32" | "f32" | "f64" | "usize" | "WorldId") => "number",
                other => panic!("{at}: no WebAssembly type for {other:?}"),
            }
        }
        _ => panic!("{at}: no WebAssembly type for this parameter"),
    }
}

fn camel(s: &str) -> String {
    let mut out = String::new();
    let mut up = false;
    for c in s.chars() {
        if c == '_' {
            up = true;
        } else if up {
            out.extend(c.to_uppercase());
            up = false;
        } else {
            out.push(c);
        }
    }
    out
}

/// The first paragraph of an item's doc comment, on one line.
fn summary(attrs: &[syn::Attribute]) -> String {
    let mut lines = Vec::new();
    for a in attrs {
        let syn::Meta::NameValue(nv) = &a.meta else {
            continue;
        };
        if !nv.path.is_ident("doc") {
            continue;
        }
        let syn::Expr::Lit(syn::ExprLit {
            lit: syn::Lit::Str(s),
            ..
        }) = &nv.value
        else {
            continue;
        };
        let line = s.value().trim().to_string();
        if line.is_empty() {
            if !lines.is_empty() {
                break;
            }
            continue;
        }
        lines.push(line);
    }
    // Intra-doc links read as plain code in TypeScript.
    lines.join(" ").replace("[`", "`").replace("`]", "`")
}

/// One export: its name, doc summary, parameters (name, type) and result.
struct Export {
    name: String,
    doc: String,
    params: Vec<(String, &'static str)>,
    ret: &'static str,
}

/// The fields of `Scalars` (`src/lib.rs`), in order, with their summaries:
/// `#[repr(C)]`, every one an f64.
fn scalars() -> Vec<(String, String)> {
    let text = std::fs::read_to_string("src/lib.rs").unwrap();
    let file = syn::parse_file(&text).unwrap();
    for item in file.items {
        let syn::Item::Struct(st) = item else {
            continue;
        };
        if st.ident != "Scalars" {
            continue;
        }
        return st
            .fields
            .iter()
            .map(|f| {
                let name = f.ident.as_ref().unwrap().to_string();
                let syn::Type::Path(p) = &f.ty else {
                    panic!("Scalars::{name} is not an f64")
                };
                assert!(p.path.is_ident("f64"), "Scalars::{name} is not an f64");
                (name, summary(&f.attrs))
            })
            .collect();
    }
    panic!("src/lib.rs has no struct Scalars");
}

fn exports(sources: &[&str]) -> Vec<Export> {
    let mut out = Vec::new();
    for src in sources {
        let text = std::fs::read_to_string(src).unwrap();
        let file = syn::parse_file(&text).unwrap();
        for item in file.items {
            let syn::Item::Fn(f) = item else { continue };
            let exported = f.attrs.iter().any(|a| match &a.meta {
                syn::Meta::Path(p) => p.is_ident("no_mangle"),
                _ => false,
            });
            let c_abi = f
                .sig
                .abi
                .as_ref()
                .and_then(|a| a.name.as_ref())
                .is_some_and(|n| n.value() == "C");
            if !exported || !c_abi {
                continue;
            }
            let name = f.sig.ident.to_string();
            let at = format!("{src}: {name}");
            let params = f
                .sig
                .inputs
                .iter()
                .map(|i| match i {
                    syn::FnArg::Typed(p) => {
                        let syn::Pat::Ident(id) = &*p.pat else {
                            panic!("{at}: a parameter that is not a name")
                        };
                        (camel(&id.ident.to_string()), ts_type(&p.ty, &at))
                    }
                    syn::FnArg::Receiver(_) => panic!("{at}: self"),
                })
                .collect();
            let ret = match &f.sig.output {
                syn::ReturnType::Default => "void",
                syn::ReturnType::Type(_, t) => ts_type(t, &at),
            };
            out.push(Export {
                name,
                doc: summary(&f.attrs),
                params,
                ret,
            });
        }
    }
    out
}

/// Each export as a method of an interface, with its doc summary.
fn declare(s: &mut String, list: &[Export]) {
    for e in list {
        if !e.doc.is_empty() {
            writeln!(s, "  /** {} */", e.doc.replace("*/", "*\\/")).unwrap();
        }
        let p: Vec<String> = e.params.iter().map(|(n, t)| format!("{n}: {t}")).collect();
        writeln!(s, "  {}({}): {};", e.name, p.join(", "), e.ret).unwrap();
    }
}

/// Each export's name, as an entry of a list.
fn names(s: &mut String, list: &[Export]) {
    for e in list {
        writeln!(s, "  '{}',", e.name).unwrap();
    }
}

fn generated() -> String {
    let mut s = String::new();
    s.push_str(
        "// Generated by crates/rill-wasm/tests/bindings.rs from the #[no_mangle] exports of\n\
         // crates/rill-wasm/src/lib.rs, bodies.rs and threads.rs: do not edit. After changing an export,\n\
         // RILL_BLESS=1 cargo test -p rill-wasm --test bindings writes this file anew.\n\n\
         /** The module's exports (pointers are byte offsets into `memory`). */\n\
         export interface RillExports {\n  memory: WebAssembly.Memory;\n",
    );
    let list = exports(&SOURCES);
    declare(&mut s, &list);
    s.push_str("}\n\n/** Every function of `RillExports`, checked on loading. */\nexport const FUNCTIONS = [\n");
    names(&mut s, &list);
    s.push_str("] as const satisfies readonly (keyof RillExports)[];\n\n");
    s.push_str(
        "/** The threaded module's own functions (crates/rill-wasm/src/threads.rs),\n \
         * besides the engine's and those the linker adds (threads.ts). */\n\
         export interface ThreadFunctions {\n",
    );
    let threads = exports(&THREAD_SOURCES);
    declare(&mut s, &threads);
    s.push_str(
        "}\n\n/** Every function of `ThreadFunctions`, checked on loading the threaded module. */\n\
         export const THREAD_FUNCTIONS = [\n",
    );
    names(&mut s, &threads);
    s.push_str("] as const satisfies readonly (keyof ThreadFunctions)[];\n\n");
    s.push_str(
        "/** Where each of the world's scalar readouts lies in the block of f64 at\n \
         * `rill_scalars` (`Scalars` in crates/rill-wasm/src/lib.rs). */\nexport const SCALAR = {\n",
    );
    let fields = scalars();
    for (i, (name, doc)) in fields.iter().enumerate() {
        writeln!(s, "  /** {doc} */\n  {}: {i},", camel(name)).unwrap();
    }
    writeln!(
        s,
        "}} as const;\n\n/** Number of f64 at `rill_scalars`. */\nexport const SCALAR_COUNT = {};",
        fields.len()
    )
    .unwrap();
    s
}

#[test]
fn the_typescript_declarations_match_the_exports() {
    let want = generated();
    let path = Path::new(OUT);
    if std::env::var_os("RILL_BLESS").is_some() {
        std::fs::write(path, &want).unwrap();
        return;
    }
    let have = std::fs::read_to_string(path).unwrap_or_default();
    assert!(
        have == want,
        "packages/rill/src/exports.gen.ts differs from the exports' signatures: \
         run RILL_BLESS=1 cargo test -p rill-wasm --test bindings"
    );
    // The block JavaScript reads is the declaration the generator read.
    assert_eq!(
        std::mem::size_of::<rill_wasm::Scalars>(),
        8 * scalars().len()
    );
    // What the generator reads: every export it knows of is there.
    assert!(want.contains("rill_set_body_state(h: number, k: number, x: number"));
    assert!(want.contains("rill_thread_alloc(tlsSize: number, tlsAlign: number): number;"));
}
