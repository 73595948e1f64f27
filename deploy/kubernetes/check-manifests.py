#!/usr/bin/python3
"""Checks seek's Kubernetes manifests offline against the API's schema, as far as this machine
has one: every field name and value type of every object, against the models of Debian's
python3-kubernetes (API 1.22). kubectl's own validation needs a live API server.

Two newer parts of the API are checked against their definitions added here: gRPC probes
(Probe.grpc, Kubernetes 1.24+) and autoscaling/v2 (1.23+, the shape of v2beta2).

    /usr/bin/python3 deploy/kubernetes/check-manifests.py      # exit 1 and the paths on a fault
"""
import pathlib
import sys

import kubernetes.client as k8s
import yaml

KINDS = {
    ("v1", "Namespace"): "V1Namespace",
    ("v1", "ConfigMap"): "V1ConfigMap",
    ("v1", "Service"): "V1Service",
    ("apps/v1", "Deployment"): "V1Deployment",
    ("apps/v1", "StatefulSet"): "V1StatefulSet",
    ("autoscaling/v2", "HorizontalPodAutoscaler"): "V2beta2HorizontalPodAutoscaler",
    ("networking.k8s.io/v1", "NetworkPolicy"): "V1NetworkPolicy",
}
# Fields newer than the client's models: (model, JSON name) -> {JSON name: type}.
ADDED = {("V1Probe", "grpc"): {"port": "int", "service": "str"}}
REQUIRED_GRPC = {"port"}
PRIMITIVES = {"str": str, "int": int, "bool": bool, "float": (int, float), "object": object}


def check(value, type_name, path, faults):
    if type_name.startswith("list["):
        if not isinstance(value, list):
            faults.append(f"{path}: expected a list, got {type(value).__name__}")
            return
        for i, item in enumerate(value):
            check(item, type_name[5:-1], f"{path}[{i}]", faults)
        return
    if type_name.startswith("dict("):
        if not isinstance(value, dict):
            faults.append(f"{path}: expected a map, got {type(value).__name__}")
            return
        inner = type_name[5:-1].split(", ", 1)[1]
        for key, item in value.items():
            check(item, inner, f"{path}.{key}", faults)
        return
    if type_name in PRIMITIVES:
        # IntOrString fields are typed "object" in the models.
        if type_name != "object" and not isinstance(value, PRIMITIVES[type_name]):
            faults.append(f"{path}: expected {type_name}, got {value!r}")
        return
    model = getattr(k8s, type_name)
    if not isinstance(value, dict):
        faults.append(f"{path}: expected an object ({type_name}), got {value!r}")
        return
    by_json = {json: attr for attr, json in model.attribute_map.items()}
    for key, item in value.items():
        if (type_name, key) in ADDED:
            fields = ADDED[(type_name, key)]
            for sub, sub_value in item.items():
                if sub not in fields:
                    faults.append(f"{path}.{key}.{sub}: no such field")
                else:
                    check(sub_value, fields[sub], f"{path}.{key}.{sub}", faults)
            for missing in REQUIRED_GRPC - set(item):
                faults.append(f"{path}.{key}.{missing}: required")
            continue
        if key not in by_json:
            faults.append(f"{path}.{key}: no such field in {type_name}")
            continue
        check(item, model.openapi_types[by_json[key]], f"{path}.{key}", faults)


def main():
    folder = pathlib.Path(__file__).parent
    kustomization = yaml.safe_load((folder / "kustomization.yaml").read_text())
    faults, objects = [], 0
    for name in kustomization["resources"]:
        for n, doc in enumerate(yaml.safe_load_all((folder / name).read_text())):
            if doc is None:
                continue
            objects += 1
            where = f"{name} (document {n + 1}, {doc.get('kind')} {doc.get('metadata', {}).get('name')})"
            model = KINDS.get((doc.get("apiVersion"), doc.get("kind")))
            if model is None:
                faults.append(f"{where}: apiVersion/kind {doc.get('apiVersion')}/{doc.get('kind')} is not checked here")
                continue
            body = {k: v for k, v in doc.items() if k not in ("apiVersion", "kind")}
            check(body, model, where, faults)
            if doc.get("metadata", {}).get("namespace", "seek") != "seek":
                faults.append(f"{where}: outside the seek namespace")
    for fault in faults:
        print(fault)
    print(f"check-manifests: {objects} objects in {len(kustomization['resources'])} files, {len(faults)} faults")
    return 1 if faults else 0


if __name__ == "__main__":
    sys.exit(main())
