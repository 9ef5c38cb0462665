# Everything in one go: kubectl apply -k deploy/k8s   (docs/deploy.md)
apiVersion: kustomize.config.k8s.io/v1beta1
kind: Kustomization
namespace: symbolizer
resources:
  - namespace.yaml
  - simulator.yaml
  - grounder.yaml
  - planner.yaml
