//! The version, the repository's address and the licence are set once, in the root
//! `Cargo.toml`'s `[workspace.package]`, and everything else either inherits them or is
//! checked against them here: `shoal --version`, the versions of the workspace's own
//! dependencies, the CHANGELOG's latest version and links, the README's pre-commit lines,
//! and every publishable crate's metadata and licence files.

mod common;

use std::path::Path;

use toml::Table;

/// A TOML file of the repository, parsed.
fn manifest(rel: &str) -> Table {
    let text = std::fs::read_to_string(common::repo(rel))
        .unwrap_or_else(|e| panic!("could not read `{rel}`: {e}"));
    text.parse()
        .unwrap_or_else(|e| panic!("`{rel}` is not TOML: {e}"))
}

/// The root manifest's `[workspace.package]` string `key`.
fn workspace_fact(key: &str) -> String {
    let root = manifest("Cargo.toml");
    root["workspace"]["package"][key]
        .as_str()
        .unwrap_or_else(|| panic!("`[workspace.package] {key}` is not a string"))
        .to_owned()
}

/// The members' folders, as the root manifest lists them, with the root itself.
fn members() -> Vec<String> {
    let root = manifest("Cargo.toml");
    let mut members: Vec<String> = root["workspace"]["members"]
        .as_array()
        .expect("a member list")
        .iter()
        .map(|m| m.as_str().expect("a member folder").to_owned())
        .collect();
    members.push(".".to_owned());
    members
}

#[test]
fn shoal_version_prints_the_workspace_version() {
    let version = workspace_fact("version");
    let out = std::process::Command::new(env!("CARGO_BIN_EXE_shoal"))
        .arg("--version")
        .output()
        .expect("shoal runs");
    assert!(out.status.success(), "`shoal --version` failed");
    let printed = String::from_utf8_lossy(&out.stdout);
    assert_eq!(printed.trim(), format!("shoal {version}"));
}

#[test]
fn every_crate_takes_the_workspace_version_and_its_own_crates_at_it() {
    let version = workspace_fact("version");
    for member in members() {
        let rel = format!("{member}/Cargo.toml");
        let package = &manifest(&rel)["package"];
        assert_eq!(
            package["version"]
                .get("workspace")
                .and_then(toml::Value::as_bool),
            Some(true),
            "`{rel}` spells its own version instead of `version.workspace = true`"
        );
    }
    let root = manifest("Cargo.toml");
    for (name, dep) in root["workspace"]["dependencies"]
        .as_table()
        .expect("a table")
    {
        if dep.get("path").is_some() {
            assert_eq!(
                dep.get("version").and_then(toml::Value::as_str),
                Some(version.as_str()),
                "`[workspace.dependencies] {name}` is a path without the workspace's version \
                 {version}: the published crate could not find it"
            );
        }
    }
}

#[test]
fn the_changelog_opens_at_the_workspace_version() {
    let version = workspace_fact("version");
    let repository = workspace_fact("repository");
    let text = std::fs::read_to_string(common::repo("CHANGELOG.md")).expect("CHANGELOG.md");
    let headings: Vec<&str> = text.lines().filter(|l| l.starts_with("## [")).collect();
    assert_eq!(
        headings.first(),
        Some(&"## [Unreleased]"),
        "Keep a Changelog starts with Unreleased"
    );
    let latest = headings
        .get(1)
        .expect("a released version under Unreleased");
    assert!(
        latest.starts_with(&format!("## [{version}] - ")),
        "the CHANGELOG's latest version is `{latest}`, the workspace's {version}"
    );
    let links: Vec<&str> = text
        .lines()
        .filter(|l| l.starts_with('[') && l.contains("]: "))
        .collect();
    assert!(!links.is_empty(), "the CHANGELOG links its versions");
    for link in links {
        let (_, url) = link.split_once("]: ").expect("a link line");
        assert!(
            url.starts_with(&repository),
            "`{link}` is not under {repository}"
        );
    }
}

#[test]
fn the_readme_s_hook_lines_name_the_repository_and_version() {
    let version = workspace_fact("version");
    let repository = workspace_fact("repository");
    let readme = std::fs::read_to_string(common::repo("README.md")).expect("README.md");
    let repos: Vec<&str> = readme
        .lines()
        .filter_map(|l| l.trim().strip_prefix("- repo: "))
        .collect();
    assert!(
        !repos.is_empty(),
        "the README shows a pre-commit `repo:` line"
    );
    for repo in repos {
        assert_eq!(
            repo, repository,
            "the README's pre-commit `repo:` is not the workspace's"
        );
    }
    for rev in readme
        .lines()
        .filter_map(|l| l.trim().strip_prefix("rev: "))
    {
        assert_eq!(rev, format!("v{version}"), "the README's pre-commit `rev:`");
    }
}

#[test]
fn every_publishable_crate_carries_its_metadata_and_both_licences() {
    let licences: Vec<(&str, Vec<u8>)> = ["LICENSE-MIT", "LICENSE-APACHE"]
        .into_iter()
        .map(|f| {
            (
                f,
                std::fs::read(common::repo(f)).expect("a licence file at the root"),
            )
        })
        .collect();
    for member in members() {
        let rel = format!("{member}/Cargo.toml");
        let package = manifest(&rel)["package"].clone();
        let name = package["name"].as_str().expect("a name").to_owned();
        // Every member's folder carries the licences, published or not (the wheel too).
        for (file, bytes) in &licences {
            let path = common::repo(member.as_str()).join(file);
            let got = std::fs::read(&path)
                .unwrap_or_else(|e| panic!("`{name}` has no {file} ({}): {e}", path.display()));
            assert_eq!(&got, bytes, "`{}` differs from the root's", path.display());
        }
        if package.get("publish").and_then(toml::Value::as_bool) == Some(false) {
            continue;
        }
        for key in [
            "description",
            "license",
            "repository",
            "readme",
            "keywords",
            "categories",
            "documentation",
        ] {
            assert!(
                package.get(key).is_some(),
                "`{name}` ({rel}) has no `{key}`"
            );
        }
        assert_eq!(
            package["documentation"].as_str(),
            Some(format!("https://docs.rs/{name}").as_str()),
            "`{name}`'s documentation link"
        );
        let readme = package["readme"].as_str().expect("a readme path");
        assert!(
            common::repo(member.as_str()).join(readme).is_file(),
            "`{name}`'s readme `{readme}` is missing"
        );
        let include: Vec<&str> = package["include"]
            .as_array()
            .unwrap_or_else(|| panic!("`{name}` lists what its package includes"))
            .iter()
            .filter_map(toml::Value::as_str)
            .collect();
        for file in ["LICENSE-MIT", "LICENSE-APACHE", readme] {
            assert!(
                include.contains(&file),
                "`{name}`'s package leaves out {file}"
            );
        }
    }
}

#[test]
fn the_python_package_links_the_repository() {
    let repository = workspace_fact("repository");
    let pyproject = manifest("python/pyproject.toml");
    let urls = pyproject["project"]["urls"]
        .as_table()
        .expect("[project.urls]");
    assert!(!urls.is_empty(), "the Python package links the project");
    for (name, url) in urls {
        let url = url.as_str().expect("a URL");
        assert!(
            url.starts_with(&repository),
            "[project.urls] {name} = {url} is not under {repository}"
        );
    }
}

#[test]
fn the_repository_s_address_is_spelled_only_where_it_must_be() {
    let repository = workspace_fact("repository");
    // The root manifest sets it; the README, the CHANGELOG and the Python package's
    // metadata cannot read a manifest, so the tests here check what they spell.
    let allowed = [
        "Cargo.toml",
        "README.md",
        "CHANGELOG.md",
        "python/pyproject.toml",
    ];
    let root = common::repo(".");
    let mut spelled = Vec::new();
    for entry in walkdir::WalkDir::new(&root)
        .into_iter()
        .filter_entry(|e| {
            !matches!(
                e.file_name().to_str(),
                Some("target" | ".git" | "node_modules")
            )
        })
        .filter_map(Result::ok)
        .filter(|e| e.file_type().is_file())
    {
        let rel = entry.path().strip_prefix(&root).expect("under the root");
        let Ok(text) = std::fs::read_to_string(entry.path()) else {
            continue;
        };
        if text.contains(&repository) && !allowed.iter().any(|a| Path::new(a) == rel) {
            spelled.push(rel.display().to_string());
        }
    }
    assert!(
        spelled.is_empty(),
        "{repository} is spelled in {spelled:?}: read it from the manifest"
    );
}
