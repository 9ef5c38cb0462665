# The grounding service. The oracle backend needs no secrets; for a VLM, switch the args to
# --backend vlm and mount the API key (docs/deploy.md).
apiVersion: apps/v1
kind: Deployment
metadata:
  name: symbolizer-grounder
  namespace: symbolizer
  labels: {app.kubernetes.io/name: symbolizer-grounder, app.kubernetes.io/part-of: symbolizer}
spec:
  replicas: 2
  selector:
    matchLabels: {app.kubernetes.io/name: symbolizer-grounder}
  template:
    metadata:
      labels: {app.kubernetes.io/name: symbolizer-grounder, app.kubernetes.io/part-of: symbolizer}
      annotations:
        prometheus.io/scrape: "true"
        prometheus.io/port: "9093"
        prometheus.io/path: /metrics
    spec:
      terminationGracePeriodSeconds: 30
      # Replicas on different nodes (and zones) where the cluster has room for it.
      topologySpreadConstraints:
        - maxSkew: 1
          topologyKey: kubernetes.io/hostname
          whenUnsatisfiable: ScheduleAnyway
          labelSelector:
            matchLabels: {app.kubernetes.io/name: symbolizer-grounder}
        - maxSkew: 1
          topologyKey: topology.kubernetes.io/zone
          whenUnsatisfiable: ScheduleAnyway
          labelSelector:
            matchLabels: {app.kubernetes.io/name: symbolizer-grounder}
      securityContext:
        runAsNonRoot: true
        runAsUser: 10001
        runAsGroup: 10001
        seccompProfile: {type: RuntimeDefault}
      containers:
        - name: grounder
          image: symbolizer:latest
          imagePullPolicy: IfNotPresent
          command: ["symbolizer-grounder"]
          args: ["--listen", "0.0.0.0:50053", "--backend", "oracle",
                 "--metrics_listen", "0.0.0.0:9093",
                 "--shutdown_grace_seconds", "20"]
          ports:
            - {name: grpc, containerPort: 50053, protocol: TCP}
            - {name: metrics, containerPort: 9093, protocol: TCP}
          readinessProbe:
            grpc: {port: 50053, service: symbolizer.v1.GroundingService}
            initialDelaySeconds: 2
            periodSeconds: 5
          livenessProbe:
            grpc: {port: 50053}
            initialDelaySeconds: 10
            periodSeconds: 10
            failureThreshold: 3
          resources:
            requests: {cpu: 250m, memory: 128Mi}
            limits: {cpu: "1", memory: 512Mi}
          securityContext:
            allowPrivilegeEscalation: false
            readOnlyRootFilesystem: true
            capabilities: {drop: ["ALL"]}
          volumeMounts:
            - {name: tmp, mountPath: /tmp}
      volumes:
        - {name: tmp, emptyDir: {}}
---
apiVersion: v1
kind: Service
metadata:
  name: symbolizer-grounder
  namespace: symbolizer
  labels: {app.kubernetes.io/name: symbolizer-grounder, app.kubernetes.io/part-of: symbolizer}
spec:
  selector: {app.kubernetes.io/name: symbolizer-grounder}
  ports:
    - {name: grpc, port: 50053, targetPort: grpc, protocol: TCP, appProtocol: grpc}
---
# Voluntary disruptions (node drains, upgrades) take down one replica at a time.
apiVersion: policy/v1
kind: PodDisruptionBudget
metadata:
  name: symbolizer-grounder
  namespace: symbolizer
  labels: {app.kubernetes.io/name: symbolizer-grounder, app.kubernetes.io/part-of: symbolizer}
spec:
  maxUnavailable: 1
  selector:
    matchLabels: {app.kubernetes.io/name: symbolizer-grounder}
---
# Only the planner calls this service; Prometheus may scrape its metrics port. (Probes come from
# the kubelet on the pod's node, which NetworkPolicies always admit.)
apiVersion: networking.k8s.io/v1
kind: NetworkPolicy
metadata:
  name: symbolizer-grounder
  namespace: symbolizer
  labels: {app.kubernetes.io/name: symbolizer-grounder, app.kubernetes.io/part-of: symbolizer}
spec:
  podSelector:
    matchLabels: {app.kubernetes.io/name: symbolizer-grounder}
  policyTypes: [Ingress]
  ingress:
    - from:
        - podSelector:
            matchLabels: {app.kubernetes.io/name: symbolizer-planner}
      ports:
        - {port: grpc, protocol: TCP}
    - from:
        - namespaceSelector: {}
      ports:
        - {port: metrics, protocol: TCP}
